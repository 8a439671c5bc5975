// `deixis check PROFILE` (FILE:LINE: message per error) and `deixis describe` (every
// registered operator and its contract; --json for the same).
#pragma once

#include <string>

namespace deixis::cli {

int Check(const std::string& path);
int Describe(const std::string& json_path);

}  // namespace deixis::cli
