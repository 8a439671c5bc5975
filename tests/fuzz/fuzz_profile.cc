// A profile (YAML), which may extend the real ones (`extends: sim.yaml` resolves in the fuzz
// folder, where the shipped profiles are linked): loaded and validated with every operator
// registered, as `deixis check` does.
#include <filesystem>

#include "graph/profile.h"
#include "graph/registry.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool linked = [] {
    std::error_code ec;
    for (const char* p : {"sim.yaml", "hupba.yaml", "two-laptops.yaml"})
      std::filesystem::create_symlink(std::string(DEIXIS_SOURCE_DIR) + "/profiles/" + p,
                                      deixis::fuzz::Dir() + "/" + p, ec);
    return true;
  }();
  (void)linked;
  const std::string path = deixis::fuzz::WriteInput("in.yaml", data, size);
  deixis::graph::GraphSpec spec;
  std::vector<deixis::graph::ProfileError> errors;
  (void)deixis::graph::LoadProfile(path, deixis::graph::Registry::Global(), &spec, &errors);
  return 0;
}
