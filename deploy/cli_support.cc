#include "deploy/cli_support.h"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>

#include "graph/registry.h"

namespace deixis::cli {

namespace {
std::atomic<graph::Executor*> g_running{nullptr};
void OnSignal(int) {
  if (graph::Executor* e = g_running.load()) e->RequestStop();
}
}  // namespace

bool LoadProfile(const std::string& path, graph::GraphSpec* spec) {
  std::vector<graph::ProfileError> errors;
  if (graph::LoadProfile(path, graph::Registry::Global(), spec, &errors)) return true;
  for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.ToString().c_str());
  std::fprintf(stderr, "deixis: %zu error%s in %s\n", errors.size(), errors.size() == 1 ? "" : "s",
               path.c_str());
  return false;
}

bool WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (f) f << text;
  if (!f) {
    std::fprintf(stderr, "deixis: cannot write %s\n", path.c_str());
    return false;
  }
  return true;
}

bool WriteJson(const std::string& path, const nlohmann::json& j) {
  return WriteText(path, j.dump(2) + "\n");
}

graph::ExecutorOptions RunOptions(const graph::GraphSpec& spec, bool fast, RunClocks* clocks) {
  graph::ExecutorOptions opt;
  if (fast) {
    opt.mode = graph::ExecutorMode::kSingle;
    opt.clock = &clocks->virt;
  } else {
    opt.mode = spec.executor.mode;
    opt.clock = &clocks->steady;
  }
  return opt;
}

StopOnSignal::StopOnSignal(graph::Executor* exec) {
  g_running = exec;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}

StopOnSignal::~StopOnSignal() { g_running = nullptr; }

}  // namespace deixis::cli
