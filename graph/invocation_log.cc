#include "graph/invocation_log.h"

#include <fmt/format.h>

namespace deixis::graph {

namespace {

uint64_t ZigZag(int64_t v) {
  return (static_cast<uint64_t>(v) << 1) ^ static_cast<uint64_t>(v >> 63);
}
int64_t UnZigZag(uint64_t v) { return static_cast<int64_t>(v >> 1) ^ -static_cast<int64_t>(v & 1); }

}  // namespace

std::string_view InvocationKindName(InvocationKind k) {
  switch (k) {
    case InvocationKind::kOpen:
      return "open";
    case InvocationKind::kTimer:
      return "timer";
    case InvocationKind::kClose:
      return "close";
    case InvocationKind::kInput:
      return "input";
  }
  return "?";
}

void InvocationEncoder::Varint(uint64_t v) {
  while (v >= 0x80) {
    buf_.push_back(static_cast<uint8_t>(v) | 0x80);
    v >>= 7;
  }
  buf_.push_back(static_cast<uint8_t>(v));
}

void InvocationEncoder::Add(const Invocation& inv) {
  if (inv.kind == InvocationKind::kInput) {
    const size_t p = static_cast<size_t>(inv.port);
    Varint(3 + p);
    // Differences wrap like the decoder's sums: any 64-bit index round-trips.
    Varint(ZigZag(static_cast<int64_t>(inv.index - next_index_[p])));
    next_index_[p] = inv.index + 1;
  } else {
    Varint(static_cast<uint64_t>(inv.kind));
  }
  Varint(ZigZag(
      static_cast<int64_t>(static_cast<uint64_t>(inv.now_ns) - static_cast<uint64_t>(last_now_))));
  last_now_ = inv.now_ns;
  ++entries_;
}

std::vector<uint8_t> InvocationEncoder::Take() {
  std::vector<uint8_t> out;
  out.swap(buf_);
  std::fill(next_index_.begin(), next_index_.end(), 0);
  last_now_ = 0;
  entries_ = 0;
  return out;
}

Status DecodeInvocations(const uint8_t* data, size_t size, size_t ports,
                         std::vector<Invocation>* out) {
  size_t at = 0;
  auto varint = [&](uint64_t* v, const char* what) -> Status {
    *v = 0;
    for (int shift = 0;; shift += 7) {
      if (at >= size)
        return DataLoss(
            fmt::format("invocation log cut short in the {} at byte {} of {}", what, at, size));
      if (shift > 63)
        return DataLoss(
            fmt::format("invocation log: the {} at byte {} is longer than 10 bytes", what, at));
      const uint8_t b = data[at++];
      if (shift == 63 && (b & 0x7e) != 0)
        return DataLoss(
            fmt::format("invocation log: the {} at byte {} does not fit 64 bits", what, at - 1));
      *v |= static_cast<uint64_t>(b & 0x7f) << shift;
      if ((b & 0x80) == 0) return OkStatus();
    }
  };
  std::vector<uint64_t> next_index(ports, 0);
  uint64_t last_now = 0;
  while (at < size) {
    const size_t begin = at;
    Invocation inv;
    uint64_t tag = 0, v = 0;
    DEIXIS_RETURN_IF_ERROR(varint(&tag, "tag"));
    if (tag >= 3) {
      if (tag - 3 >= ports)
        return DataLoss(fmt::format(
            "invocation log: the entry at byte {} names input {}, and the operator has {}", begin,
            tag - 3, ports));
      inv.kind = InvocationKind::kInput;
      inv.port = static_cast<int>(tag - 3);
      DEIXIS_RETURN_IF_ERROR(varint(&v, "message index"));
      const int64_t d = UnZigZag(v);
      uint64_t& next = next_index[inv.port];
      // The magnitude of a negative step, INT64_MIN's too (whose negation is not an int64).
      if (d < 0 && 0 - static_cast<uint64_t>(d) > next)
        return DataLoss(fmt::format(
            "invocation log: the entry at byte {} reads message index {} on input {}, below 0",
            begin, static_cast<int64_t>(next) + d, inv.port));
      inv.index = next + static_cast<uint64_t>(d);
      next = inv.index + 1;
    } else {
      inv.kind = static_cast<InvocationKind>(tag);
    }
    DEIXIS_RETURN_IF_ERROR(varint(&v, "time"));
    last_now += static_cast<uint64_t>(UnZigZag(v));
    inv.now_ns = static_cast<int64_t>(last_now);
    out->push_back(inv);
  }
  return OkStatus();
}

}  // namespace deixis::graph
