// Capture: every message of chosen topics, with its receive time, into an MCAP file (graph/mcap.h):
// one channel per topic (message encoding `flatbuffer`, the schema the type's binary flatbuffers
// schema), channel metadata saying the message type, the producer and the clock.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "graph/clock.h"
#include "graph/executor.h"
#include "graph/mcap.h"
#include "graph/profile.h"

namespace deixis::graph {

// Visualization channels derived from the raw topics as they are recorded (graph/viz: Foxglove's
// own schemas, so that the capture opens in Foxglove as a 3D scene with no plug-in).
class Visualization {
 public:
  virtual ~Visualization() = default;
  struct Out {
    std::string topic, schema;  // schema: e.g. "foxglove.SceneUpdate"
    std::vector<uint8_t> data;
  };
  // What a message of `type` becomes, at `log_ns`.
  virtual void Derive(std::string_view type, const uint8_t* data, int64_t log_ns,
                      std::vector<Out>* out) = 0;
  // The binary schema of a Foxglove type.
  virtual bool Schema(const std::string& name, std::vector<uint8_t>* bfbs) const = 0;
};

class Recorder {
 public:
  // Taps `topics` (empty: every topic of the process, the runtime's health topics too) of `exec`
  // before it runs. The log time of a message is `clock`'s time when it was published; its
  // publish time is its header's stamp.
  // With `viz`, its channels are added too (it must outlive the recorder). With `invocations`
  // (the default), what each operator of the process saw, a channel `invocations/<operator>` each
  // (graph/invocation_log.h): what exact replay needs.
  static Status Start(Executor& exec, const GraphSpec& spec, const Clock* clock, bool virtual_clock,
                      const std::vector<std::string>& topics, const std::string& path,
                      std::unique_ptr<Recorder>* out, Visualization* viz = nullptr,
                      bool invocations = true);
  // Writes the summary; the capture is readable (up to its last chunk) even without it.
  Status Finish();
  uint64_t messages() const;
  uint64_t invocation_bytes() const;  // of the invocation logs
  const std::string& path() const { return path_; }

 private:
  Recorder() = default;
  std::string path_;
  mutable std::mutex mu_;
  void WriteViz(std::string_view type, const MessagePtr& m, int64_t now);  // under mu_
  std::unique_ptr<mcap::Writer> w_;
  Visualization* viz_ = nullptr;
  std::map<std::string, uint16_t> viz_channels_;
  std::map<std::string, uint32_t> viz_seq_;
  std::map<std::string, std::pair<uint16_t, uint32_t>>
      log_channels_;  // operator -> channel, next batch
  std::map<std::string, std::string> log_metadata_;
  uint64_t log_bytes_ = 0;
  Status error_;
};

}  // namespace deixis::graph
