// Helpers for the graph tests: profiles from strings, and a run on a chosen clock.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "graph/executor.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "tests/graph/test_operators.h"

namespace deixis::testing {

inline std::string WriteTemp(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "deixis-tests";
  std::filesystem::create_directories(dir);
  auto path = dir / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(path) << text;
  return path.string();
}

// Loads a profile given as text; fails the test with the loader's errors.
inline graph::GraphSpec LoadText(const std::string& yaml, const std::string& name = "p.yaml") {
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  bool ok = graph::LoadProfile(WriteTemp(name, yaml), graph::Registry::Global(), &spec, &errors);
  std::string all;
  for (const auto& e : errors) all += e.ToString() + "\n";
  EXPECT_TRUE(ok) << all;
  return spec;
}

inline std::vector<graph::ProfileError> LoadErrors(const std::string& path) {
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  graph::LoadProfile(path, graph::Registry::Global(), &spec, &errors);
  return errors;
}

// A run of `spec` on a virtual clock (single mode) or the steady clock (threaded).
struct TestRun {
  explicit TestRun(const graph::GraphSpec& s, bool threaded = false, bool run_to_completion = true)
      : spec(s) {
    graph::ExecutorOptions opt;
    opt.quiet = true;
    opt.run_to_completion = run_to_completion;
    if (threaded) {
      opt.mode = graph::ExecutorOptions::Mode::kThreaded;
      opt.clock = &steady;
      g_work_clock = nullptr;
    } else {
      opt.mode = graph::ExecutorOptions::Mode::kSingle;
      opt.clock = &virt;
      g_work_clock = &virt;
    }
    Status st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec);
    EXPECT_TRUE(st.ok()) << st.message();
    TheRecorder().Reset();
  }
  ~TestRun() { g_work_clock = nullptr; }
  graph::RunReport Run() {
    Status st = exec->Run();
    EXPECT_TRUE(st.ok()) << st.message();
    return exec->Report();
  }
  std::vector<Seen> SeenBy(const std::string& sink) {
    std::lock_guard<std::mutex> lk(TheRecorder().mu);
    return TheRecorder().seen[sink];
  }
  graph::GraphSpec spec;
  graph::VirtualClock virt{1'000'000'000};
  graph::SteadyClock steady;
  std::unique_ptr<graph::Executor> exec;
};

inline const graph::TopicReport* FindTopic(const graph::RunReport& r, const std::string& name) {
  for (const auto& t : r.topics)
    if (t.name == name) return &t;
  return nullptr;
}
inline const graph::OperatorReport* FindOp(const graph::RunReport& r, const std::string& name) {
  for (const auto& o : r.operators)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace deixis::testing
