// The binary flatbuffers schema (.bfbs, reflection.fbs) of each message type, built once from
// messages/*.fbs with its root type set: what captures store beside the messages, and what
// replay uses to compare two messages field by field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace deixis::msg {

// False when `type` is no message type.
bool BinarySchema(std::string_view type, const uint8_t** data, size_t* size);

}  // namespace deixis::msg
