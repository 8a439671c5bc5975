// Capture: every message of chosen topics, with its receive time, into an MCAP file (graph/mcap.h):
// one channel per topic (message encoding `flatbuffer`, the schema the type's binary flatbuffers
// schema), channel metadata saying the message type, the producer and the clock.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/clock.h"
#include "graph/executor.h"
#include "graph/mcap.h"
#include "graph/profile.h"

namespace deixis::graph {

class Recorder {
 public:
  // Taps `topics` (empty: every topic of the process, the runtime's health topics too) of `exec`
  // before it runs. The log time of a message is `clock`'s time when it was published; its
  // publish time is its header's stamp.
  static Status Start(Executor& exec, const GraphSpec& spec, const Clock* clock, bool virtual_clock,
                      const std::vector<std::string>& topics, const std::string& path, std::unique_ptr<Recorder>* out);
  // Writes the summary; the capture is readable (up to its last chunk) even without it.
  Status Finish();
  uint64_t messages() const;
  const std::string& path() const { return path_; }

 private:
  Recorder() = default;
  std::string path_;
  mutable std::mutex mu_;
  std::unique_ptr<mcap::Writer> w_;
  Status error_;
};

}  // namespace deixis::graph
