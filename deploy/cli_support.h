// What the commands share: loading a profile with its errors printed, writing a --json file, the
// executor options of a run, and stopping a run on SIGINT/SIGTERM.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "graph/clock.h"
#include "graph/executor.h"
#include "graph/profile.h"

namespace deixis::cli {

// Loads and validates a profile; on failure prints each error as FILE:LINE: message and a count.
bool LoadProfile(const std::string& path, graph::GraphSpec* spec);

// Writes `text` to `path`; on failure says so on stderr ("deixis: cannot write PATH").
bool WriteText(const std::string& path, const std::string& text);
// Writes `j` (indented) to `path`, as WriteText.
bool WriteJson(const std::string& path, const nlohmann::json& j);

// A run's executor: the profile's mode on the steady clock, or with `fast` one thread on the
// virtual clock (as fast as the machine goes, the same outputs).
struct RunClocks {
  graph::SteadyClock steady;
  graph::VirtualClock virt;
};
graph::ExecutorOptions RunOptions(const graph::GraphSpec& spec, bool fast, RunClocks* clocks);

// While it lives, SIGINT and SIGTERM ask `exec` to stop (it ends its run and reports as usual).
class StopOnSignal {
 public:
  explicit StopOnSignal(graph::Executor* exec);
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
};

}  // namespace deixis::cli
