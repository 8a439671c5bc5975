deixis_operator(NAME depth_ingest SRCS depth_ingest.cc
  DEPS deixis_datasets deixis_simulator deixis_speech nlohmann_json::nlohmann_json)
