// `deixis listen WAV...`: yes/no answers from WAV files, with the recogniser the graph's
// speech_input uses.
#pragma once

#include <string>
#include <vector>

namespace deixis::cli {

int Listen(const std::vector<std::string>& wavs, const std::string& model, const std::string& json);

}  // namespace deixis::cli
