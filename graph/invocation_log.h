// What each operator saw: one entry per invocation (Open, each Process, each OnTimer, Close), with
// the input that woke it and the clock time its context gave it. A capture keeps one log per
// operator (graph/capture.h); exact replay (graph/replay.h) drives the operator with it and no
// scheduler of its own, so a capture made live, threaded or in one process of a deployment replays
// byte for byte.
//
// The encoding is a few bytes an invocation, in batches that each decode alone:
//   tag     varint: 0 Open, 1 OnTimer, 2 Close, 3 + p a message on input p (the profile's order)
//   index   (inputs only) zigzag varint: the message's position among its topic's messages in
//           this process, less (the previous index on that input + 1); usually 0, one byte
//   now     zigzag varint: the context's time less the previous entry's (the first: less 0)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "graph/status.h"

namespace deixis::graph {

enum class InvocationKind : uint8_t { kOpen = 0, kTimer = 1, kClose = 2, kInput = 3 };
std::string_view InvocationKindName(InvocationKind k);

struct Invocation {
  InvocationKind kind = InvocationKind::kOpen;
  int port = -1;       // kInput: which input
  uint64_t index = 0;  // kInput: the message's position among its topic's messages in this process
  int64_t now_ns = 0;  // what ctx.NowNs() returned throughout the invocation
  bool operator==(const Invocation&) const = default;
};

// MCAP: one channel per operator, topic `invocations/<operator>`, this message encoding and no
// schema; its metadata names the operator, its process, the seed and the capture's clock.
inline constexpr std::string_view kInvocationEncoding = "deixis.invocations.v1";
inline constexpr std::string_view kInvocationTopicPrefix = "invocations/";

class InvocationEncoder {
 public:
  explicit InvocationEncoder(size_t ports) : next_index_(ports, 0) {}
  void Add(const Invocation& inv);
  size_t bytes() const { return buf_.size(); }
  size_t entries() const { return entries_; }
  // The batch so far; the encoder starts a new one (which decodes without this one).
  std::vector<uint8_t> Take();

 private:
  void Varint(uint64_t v);
  std::vector<uint8_t> buf_;
  std::vector<uint64_t> next_index_;
  int64_t last_now_ = 0;
  size_t entries_ = 0;
};

// Appends the batch's entries to `out`. A batch that does not decode (cut short, an input the
// operator does not have, an index below zero, a number too long) is a DataLoss error saying where.
Status DecodeInvocations(const uint8_t* data, size_t size, size_t ports,
                         std::vector<Invocation>* out);

}  // namespace deixis::graph
