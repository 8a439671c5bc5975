add_executable(deixis main.cc)
target_link_libraries(deixis PRIVATE deixis_graph deixis_operators CLI11::CLI11)
