// `deixis replay CAPTURE PROFILE` (deterministic replay; the first difference reported) and
// `deixis inspect CAPTURE` (what a capture holds).
#pragma once

#include <string>

namespace deixis::cli {

int Replay(const std::string& capture, const std::string& profile, bool system, bool update,
           double tolerance_ms, const std::string& json);
int Inspect(const std::string& capture, const std::string& json, const std::string& topic,
            bool events);

}  // namespace deixis::cli
