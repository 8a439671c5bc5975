// `deixis check PROFILE` (FILE:LINE: message per error) and `deixis describe` (every
// registered operator and its contract; --json for the same).
#pragma once

#include <string>

namespace deixis::cli {

int Check(const std::string& path);
// --markdown: the operators' reference, docs/operators.md.
int Describe(const std::string& json_path, const std::string& markdown_path = "");

}  // namespace deixis::cli
