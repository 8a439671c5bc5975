#include "graph/message.h"

#include <fmt/format.h>

namespace deixis::graph {

Status MessageFromBytes(std::string_view type_name, std::vector<uint8_t> bytes, MessagePtr* out) {
  const msg::MessageTypeInfo* info = msg::FindMessageType(type_name);
  if (info == nullptr) return InvalidArgument(fmt::format("unknown message type '{}'", type_name));
  if (!info->verify(bytes.data(), bytes.size())) {
    return DataLoss(fmt::format("{} bytes do not verify as a {} message", bytes.size(), type_name));
  }
  *out = std::make_shared<const MessageBuffer>(info->name, std::move(bytes));
  return OkStatus();
}

Status MessageFromView(std::string_view type_name, const uint8_t* data, size_t size,
                       std::shared_ptr<const void> owner, MessagePtr* out) {
  const msg::MessageTypeInfo* info = msg::FindMessageType(type_name);
  if (info == nullptr) return InvalidArgument(fmt::format("unknown message type '{}'", type_name));
  if (!info->verify(data, size))
    return DataLoss(fmt::format("{} bytes do not verify as a {} message", size, type_name));
  *out = std::make_shared<const MessageBuffer>(info->name, data, size, std::move(owner));
  return OkStatus();
}

}  // namespace deixis::graph
