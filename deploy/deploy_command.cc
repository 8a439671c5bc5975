#include "deploy/deploy_command.h"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "deploy/cli_support.h"
#include "graph/dds_transport.h"
#include "graph/profile.h"
#include "graph/registry.h"

extern char** environ;

namespace deixis::cli {

namespace {

volatile sig_atomic_t g_stop = 0;
void OnStop(int) { g_stop = 1; }

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

}  // namespace

int Deploy(const std::string& profile, const std::string& host, bool print,
           const std::string& self) {
  graph::GraphSpec spec;
  if (!LoadProfile(profile, &spec)) return 1;
  const graph::HostSpec* h = nullptr;
  for (const auto& x : spec.hosts)
    if (x.name == host) h = &x;
  if (h == nullptr) {
    std::vector<std::string> names;
    for (const auto& x : spec.hosts) names.push_back(x.name);
    std::fprintf(stderr, "deixis deploy: %s has no host '%s' (hosts: %s)\n", profile.c_str(),
                 host.c_str(), fmt::format("{}", fmt::join(names, ", ")).c_str());
    return 1;
  }
  // The processes placed on this host (and that have operators), and the topics crossing processes.
  std::set<std::string> used;
  for (const auto& op : spec.operators) used.insert(op.process);
  std::vector<std::string> procs;
  for (const auto& p : spec.processes)
    if (p.host == host && used.count(p.name)) procs.push_back(p.name);
  std::set<size_t> classes;
  for (const auto& t : spec.topics) {
    if (t.producer < 0) continue;
    const std::string& from = spec.operators[t.producer].process;
    for (const auto& op : spec.operators)
      for (const auto& in : op.inputs)
        if (in.topic == t.name && op.process != from)
          classes.insert(graph::dds::kSizeClasses[graph::dds::SizeClassFor(
              graph::dds::MaxMessageBytes(t.type))]);
  }
  graph::dds::Options o;
  o.domain = spec.transport.domain;
  o.system = spec.transport.system;
  o.multicast = spec.transport.multicast;
  o.shared_memory = spec.transport.shared_memory;
  o.address = h->address;
  for (const auto& x : spec.hosts) o.peers.push_back(x.address);
  const std::string roudi_toml = graph::dds::RouDiConfig(
      std::vector<size_t>(classes.begin(), classes.end()), 32, graph::dds::OwnGroup());
  // With DDS Security every topic goes over the network path (dds_transport.h): no RouDi to start.
  const bool want_roudi =
      spec.transport.shared_memory && spec.transport.security.empty() && !classes.empty();

  if (print) {
    std::printf("# deixis deploy %s --host %s (%s): %zu process%s\n", profile.c_str(), host.c_str(),
                h->address.c_str(), procs.size(), procs.size() == 1 ? "" : "es");
    if (want_roudi)
      std::printf("iox-roudi -c <the RouDi configuration below>   # unless a RouDi runs already\n");
    if (!spec.transport.security.empty())
      std::printf(
          "# DDS Security: each process's identity, the governance and the permissions in %s "
          "(deixis keys)\n",
          spec.transport.security.c_str());
    for (const auto& p : procs)
      std::printf("%s run %s --process %s\n", self.c_str(), profile.c_str(), p.c_str());
    std::printf(
        "# Cyclone DDS configuration (every process here; shared memory only when RouDi "
        "runs)\n%s\n",
        graph::dds::CycloneConfig(o, want_roudi).c_str());
    std::printf(
        "# RouDi configuration (pools for payloads of %s bytes, each + 104 bytes of chunk "
        "header)\n%s# end\n",
        fmt::format("{}", fmt::join(classes, ", ")).c_str(), roudi_toml.c_str());
    return 0;
  }
  if (procs.empty()) {
    std::fprintf(stderr, "deixis deploy: %s places no operator on host %s\n", profile.c_str(),
                 host.c_str());
    return 1;
  }
  signal(SIGTERM, OnStop);
  signal(SIGINT, OnStop);
  pid_t roudi = -1;
  if (want_roudi && !graph::dds::RouDiRunning()) {
    // Where the runtime looks for the pools of the RouDi that runs (dds::RouDiPools); once RouDi
    // has read it, the file is replaced (atomically: RouDi may still be reading the first one)
    // by one that names RouDi's pid, so that a stale file is never taken for a later RouDi's.
    const std::string cfg = graph::dds::kDeployedRouDiConfig;
    std::ofstream(cfg) << roudi_toml;
    roudi = Spawn({"iox-roudi", "-c", cfg, "-l", "warning"});
    if (roudi > 0) {
      const std::string next = cfg + ".next";
      std::ofstream(next) << fmt::format("# pid {}\n", roudi) << roudi_toml;
      std::filesystem::rename(next, cfg);
    }
    for (int i = 0; i < 50 && !graph::dds::RouDiRunning(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::printf("deploy: RouDi %s (pid %d)\n",
                graph::dds::RouDiRunning() ? "started" : "did NOT start", roudi);
  }
  struct Child {
    std::string process;
    pid_t pid = -1;
    int restarts = 0;
    std::chrono::steady_clock::time_point restart_at{};
  };
  std::vector<Child> children;
  for (const auto& p : procs) {
    Child c{p};
    c.pid = Spawn({self, "run", profile, "--process", p});
    std::printf("deploy: started %s (pid %d)\n", p.c_str(), c.pid);
    children.push_back(c);
  }
  std::fflush(stdout);
  // Supervision: a process that ends is started again after 1, 2, 4 ... 30 s.
  while (!g_stop) {
    int status = 0;
    const pid_t dead = waitpid(-1, &status, WNOHANG);
    const auto now = std::chrono::steady_clock::now();
    for (auto& c : children) {
      if (dead > 0 && dead == c.pid) {
        const int backoff = std::min(30, 1 << std::min(c.restarts, 5));
        std::printf("deploy: %s (pid %d) ended (%s); restarting it in %d s\n", c.process.c_str(),
                    c.pid,
                    WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status)).c_str()
                                      : fmt::format("signal {}", WTERMSIG(status)).c_str(),
                    backoff);
        std::fflush(stdout);
        c.pid = -1;
        c.restart_at = now + std::chrono::seconds(backoff);
      }
      if (c.pid < 0 && now >= c.restart_at) {
        c.pid = Spawn({self, "run", profile, "--process", c.process});
        ++c.restarts;
        std::printf("deploy: restarted %s (pid %d, restart %d)\n", c.process.c_str(), c.pid,
                    c.restarts);
        std::fflush(stdout);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& c : children)
    if (c.pid > 0) kill(c.pid, SIGTERM);
  for (auto& c : children)
    if (c.pid > 0) waitpid(c.pid, nullptr, 0);
  if (roudi > 0) {
    kill(roudi, SIGTERM);
    waitpid(roudi, nullptr, 0);
    std::filesystem::remove(graph::dds::kDeployedRouDiConfig);
  }
  std::printf("deploy: stopped\n");
  return 0;
}

}  // namespace deixis::cli
