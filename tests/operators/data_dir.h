// Where the real recordings are; tests that need them skip (with the reason) when they are absent.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace deixis::testing {

inline std::string DataDir(const std::string& sub) {
  const char* env = std::getenv("DEIXIS_DATA_DIR");
  std::filesystem::path p = std::filesystem::path(env ? env : DEIXIS_DATA_DIR) / sub;
  return std::filesystem::is_directory(p) ? p.string() : std::string();
}

#define DEIXIS_REQUIRE_DATA(var, sub)                                                   \
  const std::string var = ::deixis::testing::DataDir(sub);                              \
  if (var.empty())                                                                      \
  GTEST_SKIP() << "the real recordings are not here (" << DEIXIS_DATA_DIR << "/" << sub \
               << " is missing; set DEIXIS_DATA_DIR)"

}  // namespace deixis::testing
