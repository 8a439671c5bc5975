// The injected clock. Operators read time only through their Context, which reads one of these:
// a steady clock when live, a virtual clock that tests and replay advance.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

namespace deixis::graph {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t NowNs() const = 0;
  // True when time only moves when someone advances it (the executor then jumps to the next event).
  virtual bool is_virtual() const = 0;
};

class SteadyClock final : public Clock {
 public:
  int64_t NowNs() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  bool is_virtual() const override { return false; }
};

class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(int64_t start_ns = 0) : now_(start_ns) {}
  int64_t NowNs() const override { return now_.load(std::memory_order_acquire); }
  bool is_virtual() const override { return true; }
  // Time never goes backwards: advancing to the past is a no-op.
  void AdvanceTo(int64_t t_ns) {
    int64_t cur = now_.load(std::memory_order_acquire);
    while (t_ns > cur && !now_.compare_exchange_weak(cur, t_ns, std::memory_order_acq_rel)) {
    }
  }
  void AdvanceBy(int64_t d_ns) { AdvanceTo(NowNs() + d_ns); }

 private:
  std::atomic<int64_t> now_;
};

}  // namespace deixis::graph
