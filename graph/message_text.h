// Any message as JSON text, by its binary schema (flatbuffers' own text generator): what
// `deixis inspect --topic` prints, for people and scripts.
#pragma once

#include <string>
#include <string_view>

#include "graph/status.h"

namespace deixis::graph {

// One line of strict JSON. The buffer must have been verified.
Status MessageToJson(std::string_view type, const uint8_t* data, std::string* out);

}  // namespace deixis::graph
