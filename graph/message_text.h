// Any message as JSON text, by its binary schema (flatbuffers' own text generator): what
// `deixis inspect --topic` prints, for people and scripts.
#pragma once

#include <string>
#include <string_view>

#include "graph/status.h"

namespace deixis::graph {

// One line of strict JSON. The buffer must have been verified.
Status MessageToJson(std::string_view type, const uint8_t* data, std::string* out);

// Whether a binary schema (.bfbs) from outside (a capture's) can be used to walk messages: its
// buffer verifies, it has a root table, and every type index in it (a field's table, struct,
// union or enum) is within the schema's lists. flatbuffers' own verifier checks the buffer only,
// and the reflection walk then indexes without a check. `why`: what is wrong.
bool SchemaIsSound(const uint8_t* bfbs, size_t size, std::string* why);

}  // namespace deixis::graph
