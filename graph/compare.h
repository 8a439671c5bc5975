// Field-by-field comparison of two messages of one type, by its binary flatbuffers schema (what
// replay reports as the first difference: the field's path and both values).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace deixis::graph {

struct FieldDifference {
  std::string field;     // e.g. "candidates[1].centroid.x"
  std::string expected;  // in the capture
  std::string got;       // in the replay
};

struct CompareOptions {
  // What legitimately differs between two runs of the same graph on the same inputs:
  // `header.trace` (when each hop received and emitted: the clock of that run) is never compared.
  bool skip_trace = true;
  // Times (64-bit integer fields named *_ns) may differ by this much: 0 for a capture made on the
  // virtual clock; for one made live, the microseconds each operator took show up in the times
  // it stamped (the replay's virtual clock does not run while operators compute).
  int64_t time_tolerance_ns = 0;
  // Or: times are not compared at all, only measured: the largest difference goes here (when set).
  bool measure_times = false;
  int64_t* max_time_shift_ns = nullptr;
};

// nullopt when equal. `bfbs` is the root type's binary schema; both buffers must be verified.
std::optional<FieldDifference> CompareMessages(const uint8_t* bfbs, const uint8_t* expected,
                                               const uint8_t* got, const CompareOptions& options);

}  // namespace deixis::graph
