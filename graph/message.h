// An immutable, typed message buffer shared by reference between the operators of one process.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "flatbuffers/flatbuffers.h"
#include "graph/status.h"
#include "messages/messages.h"

namespace deixis::graph {

class MessageBuffer {
 public:
  // Takes a finished builder's buffer without copying it.
  MessageBuffer(std::string_view type, flatbuffers::DetachedBuffer buf)
      : type_(type), detached_(std::move(buf)), data_(detached_.data()), size_(detached_.size()) {}
  // Takes bytes that came from a file or another process; use FromBytes, which verifies them.
  MessageBuffer(std::string_view type, std::vector<uint8_t> bytes)
      : type_(type), bytes_(std::move(bytes)), data_(bytes_.data()), size_(bytes_.size()) {}
  // Reads bytes in place that `owner` keeps alive (a shared-memory chunk or a received sample of
  // another process, held until the last reader drops this buffer); use MessageFromView.
  MessageBuffer(std::string_view type, const uint8_t* data, size_t size,
                std::shared_ptr<const void> owner)
      : type_(type), owner_(std::move(owner)), data_(data), size_(size) {}

  MessageBuffer(const MessageBuffer&) = delete;
  MessageBuffer& operator=(const MessageBuffer&) = delete;

  std::string_view type() const { return type_; }
  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  const msg::Header* header() const { return msg::HeaderOf(data_); }

  // The typed root; nullptr when this buffer is of another type.
  template <msg::MessageType T>
  const T* As() const {
    return type_ == msg::TypeName<T>() ? flatbuffers::GetRoot<T>(data_) : nullptr;
  }

 private:
  std::string_view type_;  // points at static storage (msg::TypeName)
  flatbuffers::DetachedBuffer detached_;
  std::vector<uint8_t> bytes_;
  std::shared_ptr<const void> owner_;
  const uint8_t* data_;
  size_t size_;
};

using MessagePtr = std::shared_ptr<const MessageBuffer>;

// Verifies `bytes` as a `type_name` message (flatbuffers Verifier) before anything reads them.
// Fails with a message naming the type and size when the type is unknown or the buffer is
// malformed.
Status MessageFromBytes(std::string_view type_name, std::vector<uint8_t> bytes, MessagePtr* out);
// The same, in place: verifies the `size` bytes at `data` (kept alive by `owner`) without copying.
Status MessageFromView(std::string_view type_name, const uint8_t* data, size_t size,
                       std::shared_ptr<const void> owner, MessagePtr* out);

}  // namespace deixis::graph
