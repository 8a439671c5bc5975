// A process of the runtime's zero-copy test: runs the operators a profile places in process P
// (threaded, steady clock) for a while, then prints where each test source built its frames and
// where each test sink was handed them: "NAME frame I at SEGMENT+OFFSET" when the byte lies in a
// /dev/shm mapping, "NAME frame I at heap" otherwise; and each topic's path from the run report.
//   graph_dds_peer PROFILE PROCESS DURATION_S
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "graph/clock.h"
#include "graph/executor.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "tests/graph/shm_maps.h"
#include "tests/graph/test_operators.h"

using namespace deixis;

int main(int argc, char** argv) {
  if (argc != 4) return 2;
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  if (!graph::LoadProfile(argv[1], graph::Registry::Global(), &spec, &errors)) {
    for (const auto& e : errors)
      std::printf("error %s:%d: %s\n", e.loc.file.c_str(), e.loc.line, e.message.c_str());
    return 1;
  }
  graph::SteadyClock clock;
  graph::ExecutorOptions opt;
  opt.mode = graph::ExecutorOptions::Mode::kThreaded;
  opt.clock = &clock;
  opt.process = argv[2];
  opt.duration_s = std::atof(argv[3]);
  opt.quiet = true;
  std::unique_ptr<graph::Executor> exec;
  if (auto st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec); !st.ok()) {
    std::printf("error %s\n", st.message().c_str());
    return 1;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  if (auto st = exec->Run(); !st.ok()) {
    std::printf("error %s\n", st.message().c_str());
    return 1;
  }
  // Where the bytes were, read while the messages' memory is still mapped.
  {
    auto& rec = testing::TheRecorder();
    std::lock_guard<std::mutex> lk(rec.mu);
    for (const auto& [name, seen] : rec.seen)
      for (const auto& s : seen) {
        std::string where = "heap";
        size_t off = 0;
        if (testing::ShmOffset(s.last, &where, &off)) where += "+" + std::to_string(off);
        std::printf("%s frame %u at %s\n", name.c_str(), s.frame_index, where.c_str());
      }
  }
  for (const auto& t : exec->Report().topics)
    std::printf("topic %s messages %llu path %s qos %s\n", t.name.c_str(),
                static_cast<unsigned long long>(t.messages), t.transport.c_str(), t.qos.c_str());
  return 0;
}
