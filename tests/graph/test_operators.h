// Operators that exist only in the tests: a paced source, a relay that can take time, a sink that
// records what it saw, and a gesture/response pair for end-to-end deadlines.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "graph/clock.h"
#include "graph/operator.h"

namespace deixis::testing {

struct Seen {
  const uint8_t* data;  // address of the buffer the operator was handed
  uint32_t frame_index;
  uint64_t seq;
  int64_t at_ns;  // clock when handed over
  const uint8_t* last =
      nullptr;  // its last byte (a builder builds from the end: where the producer started)
  std::thread::id thread{};  // the thread the operator was invoked on
};

// What the sinks saw, by sink name; and, by source name, where each frame was built (`last`: the
// last byte of the builder's buffer before Emit). Tests reset it.
struct Recorder {
  std::mutex mu;
  std::map<std::string, std::vector<Seen>> seen;
  std::map<std::string, bool> closed;
  void Reset() {
    std::lock_guard<std::mutex> lk(mu);
    seen.clear();
    closed.clear();
  }
};
Recorder& TheRecorder();

// The virtual clock that `test_relay` and `test_responder` advance to simulate work (tests set it).
extern graph::VirtualClock* g_work_clock;

}  // namespace deixis::testing
