// The in-process executor: runs the operators of one process of a validated graph.
//
// Topics hand the immutable message buffer over by reference: every subscriber reads the very bytes
// the publisher's builder wrote. Delivery per topic is in order. Each input has a bounded queue
// with its declared policy: keep_last drops the oldest message (counted per input, reported), block
// makes the publisher wait for space (in single mode, where nobody can wait, the queue grows
// instead: it never drops).
//
// Two modes, same results when no queue overflows:
//   single    one thread, a fixed order: the most downstream ready operator runs first, so a sensor
//             frame goes through the whole graph before the next is read; timers fire when no
//             message is pending. With a VirtualClock the executor jumps from event to event
//             (tests, --fast, replay): deterministic.
//   threaded  one thread per operator, steady clock: live runs.
//
// Deadlines (DESIGN.md section 5), each miss a DeadlineMiss on `health.deadlines` and a counter:
//   period      an input with period_ms saw no message for longer than that (once per period)
//   budget      an operator's handling of one message (or timer) took longer than budget_ms
//   end_to_end  a message on `to` caused by a message on `from` (found through the header trace)
//               came later than budget_ms after the `from` message's stamp_ns
// Deadlines are measured on the injected clock; the handling-time statistics of the report on the
// steady clock (so that --fast still tells where the CPU time goes).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "graph/clock.h"
#include "graph/histogram.h"
#include "graph/invocation_log.h"
#include "graph/profile.h"
#include "graph/registry.h"

namespace deixis::graph {

struct ExecutorOptions {
  using Mode = ExecutorMode;  // the profile's `executor: mode`, or single for --fast and replay
  Mode mode = Mode::kSingle;
  Clock* clock = nullptr;  // required; a VirtualClock requires kSingle
  std::string process;     // run only the operators placed here ("" : the only process)
  double duration_s = -1;  // < 0: the profile's executor.duration_s
  bool quiet = false;      // no health lines on stderr
  // When set and it returns an operator for a spec, that instance runs instead of the registry's
  // (replay puts its captured sources in place of the real ones).
  std::function<std::unique_ptr<Operator>(const OperatorSpec&)> make_operator;
  // Driven by a capture (exact replay, Executor::Drive): no transport, inputs from other processes
  // allowed, and what an operator publishes goes to the taps only, never to its subscribers (each
  // operator reads the captured messages instead).
  bool isolated = false;
  // Threaded mode: a cheap operator whose worker is idle may be run by the worker of the operator
  // that published its input, right after that operator's invocation, instead of being woken
  // (ExecutorImpl::Worker). Off: every operator only ever runs on its own thread.
  bool run_to_completion = true;
};

// What drives an isolated executor: each operator's recorded invocations (graph/invocation_log.h).
struct DriveSpec {
  std::map<std::string, std::vector<Invocation>> logs;  // by operator name
  // Message `index` of topic `topic` (the spec's index) as the captured process received it;
  // nullptr when the capture does not hold it.
  std::function<MessagePtr(int topic, uint64_t index)> message;
  // Called before each invocation: the operator and its entry in its log (0: Open).
  std::function<void(const OperatorSpec&, size_t entry)> before;
};

struct TopicReport {
  std::string name, type;
  uint64_t messages = 0;
  uint64_t drops = 0;     // over all its subscribers' queues
  std::string transport;  // in process, dds shared memory, dds udp, dds shared memory + udp
  std::string qos;        // of a DDS topic, e.g. "reliable, keep last 8, volatile" ("" in process)
};
struct OperatorReport {
  std::string name, type;
  uint64_t handled = 0;                        // messages processed
  uint64_t timers = 0;                         // OnTimer calls
  uint64_t errors = 0;                         // error Status returned
  uint64_t drops = 0;                          // messages dropped from its input queues
  int64_t p50_ns = 0, p99_ns = 0, max_ns = 0;  // handling time, steady clock
};
struct EndToEndReport {
  std::string name, from, to;
  int64_t budget_ns = 0;
  uint64_t count = 0, misses = 0, unanswered = 0;
  int64_t p50_ns = 0, p99_ns = 0, max_ns = 0;
};
struct RunReport {
  std::string profile, process, mode;
  bool virtual_clock = false;
  double wall_time_s = 0;   // steady clock
  double clock_time_s = 0;  // injected clock (equals wall time when live)
  std::vector<TopicReport> topics;
  std::vector<OperatorReport> operators;
  uint64_t period_misses = 0, budget_misses = 0, end_to_end_misses = 0, liveliness_misses = 0;
  std::vector<EndToEndReport> end_to_end;
  uint64_t health_events = 0;
  std::string stop_reason;  // "sources ended", "duration", "signal", "error: ..."
};

class ExecutorImpl;

class Executor {
 public:
  // Builds the operators (Create) of the chosen process. Fails with a message when the process is
  // unknown or when an edge leaves it (cross-process transport is the DDS layer's job).
  static Status Create(const GraphSpec& spec, const Registry& registry, ExecutorOptions options,
                       std::unique_ptr<Executor>* out);
  ~Executor();

  // Calls a function on every message published on `topic`, on the publisher's thread (tests,
  // recording). Before Run only. A message from another process lies in DDS's memory: one kept
  // beyond the executor's life must be copied (MessageFromBytes of its bytes).
  Status Tap(std::string_view topic, std::function<void(const MessagePtr&)> fn);

  // Opens the operators, runs until the sources end, the duration passes or Stop is called, then
  // closes them. Returns the first Open/Close failure, else OK.
  Status Run();
  // Records what each operator of this process sees (graph/invocation_log.h): a batch of a
  // operator's log goes to `sink` when it reaches `batch_bytes`, on that operator's thread, and the
  // rest after the run. Before Run only.
  Status LogInvocations(std::function<void(const OperatorSpec&, std::vector<uint8_t>)> sink,
                        size_t batch_bytes = 4096);
  // Instead of Run, for an executor made with `isolated`: opens, drives and closes every operator
  // that is not a source with its own log, in its order and at its times; the sources are not
  // run (their outputs are the capture's). Stops at the first log it cannot follow.
  Status Drive(const DriveSpec& spec);
  // Safe from any thread and from a signal handler (stores an atomic only).
  void RequestStop();

  RunReport Report() const;

 private:
  friend class Context;
  explicit Executor(std::unique_ptr<ExecutorImpl> impl);
  std::unique_ptr<ExecutorImpl> impl_;
};

}  // namespace deixis::graph
