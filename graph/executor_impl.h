// The executor's insides (graph/executor.h is its interface), split by concern over
// executor.cc (set-up, run, the facade), executor_schedule.cc (the two schedulers and invoking),
// executor_transport.cc (the DDS bridge and publishing), executor_monitor.cc (health, deadlines,
// the report), executor_replay.cc (invocation logs, exact replay) and context.cc (Context).
#pragma once

#include <fmt/format.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <queue>
#include <set>
#include <thread>

#include "graph/dds_transport.h"
#include "graph/executor.h"
#include "graph/invocation_log.h"

namespace deixis::graph {
// The executor's own types, shared by its translation units (executor*.cc); not an interface.
namespace executor_detail {

inline int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline uint64_t Fnv1a(std::string_view s, uint64_t seed) {
  uint64_t h = 1469598103934665603ull ^ seed;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// A flatbuffers allocator over a DDS writer's loaned sample: the builder of an output whose topic
// goes to another process on this host writes the message straight into the shared-memory chunk
// (flatbuffers build downwards, from the end of the buffer: the message ends where the envelope's
// data ends, as dds::Writer::Publish expects), so publishing it is handing the chunk over. The
// builder starts at the loan's full capacity, so it never reallocates within the loan; a message
// that outgrows it spills onto the heap (and is then refused with its size by the envelope).
class LoanAllocator final : public flatbuffers::Allocator {
 public:
  explicit LoanAllocator(dds::Writer* w) : writer_(w) {}
  uint8_t* allocate(size_t n) override {
    if (data_ == nullptr && !writer_->Loan(&data_, &capacity_).ok()) data_ = nullptr;
    if (data_ != nullptr && !in_use_ && n <= capacity_) {
      in_use_ = true;
      return data_ + capacity_ - n;
    }
    return new uint8_t[n];
  }
  void deallocate(uint8_t* p, size_t) override {
    if (InLoan(p))
      in_use_ = false;  // the loan itself stays out until published (or reused)
    else
      delete[] p;
  }
  uint8_t* reallocate_downward(uint8_t* old_p, size_t old_size, size_t new_size, size_t in_use_back,
                               size_t in_use_front) override {
    uint8_t* p = new uint8_t[new_size];
    memcpy_downward(old_p, old_size, p, new_size, in_use_back, in_use_front);
    deallocate(old_p, old_size);
    return p;
  }
  // The finished message lies in the loan, ending at its end.
  bool Holds(const uint8_t* p, size_t size) const {
    return InLoan(p) && p + size == data_ + capacity_;
  }
  void Published() { data_ = nullptr, in_use_ = false; }  // the next message gets a new loan

 private:
  bool InLoan(const uint8_t* p) const {
    return data_ != nullptr && p >= data_ && p < data_ + capacity_;
  }
  dds::Writer* writer_;
  uint8_t* data_ = nullptr;
  size_t capacity_ = 0;
  bool in_use_ = false;
};

inline std::string QosText(const TopicQos& q) {
  return fmt::format("{}, keep last {}, {}", q.reliable ? "reliable" : "best effort", q.depth,
                     q.transient_local ? "transient local" : "volatile");
}

constexpr uint16_t kNoTopic = 0xFFFF;
constexpr size_t kMaxTraceHops = 32;

struct Delivery {
  MessagePtr msg;
  uint64_t arrival = 0;  // global arrival order, to keep order across a node's inputs
  uint64_t index = 0;    // the message's position among its topic's messages in this process
};

// A bounded FIFO without steady-state allocation. Grows only for `block` queues in single mode.
class Ring {
 public:
  explicit Ring(size_t capacity) : buf_(capacity) {}
  bool empty() const { return n_ == 0; }
  bool full() const { return n_ == buf_.size(); }
  const Delivery& front() const { return buf_[head_]; }
  void Push(Delivery d) {
    if (full()) Grow();
    buf_[(head_ + n_) % buf_.size()] = std::move(d);
    ++n_;
  }
  Delivery Pop() {
    Delivery d = std::move(buf_[head_]);
    head_ = (head_ + 1) % buf_.size();
    --n_;
    return d;
  }

 private:
  void Grow() {
    std::vector<Delivery> nb(buf_.size() * 2);
    for (size_t i = 0; i < n_; ++i) nb[i] = std::move(buf_[(head_ + i) % buf_.size()]);
    buf_.swap(nb);
    head_ = 0;
  }
  std::vector<Delivery> buf_;
  size_t head_ = 0, n_ = 0;
};

struct InputState {
  InputState(const InputSpec* s, int t) : spec(s), topic(t), q(static_cast<size_t>(s->queue)) {}
  const InputSpec* spec;
  int topic;
  Ring q;
  uint64_t drops = 0;
  std::atomic<int64_t> last_arrival{0};
  int64_t next_check = 0;
  uint64_t misses = 0;
};

struct TopicState {
  const TopicSpec* spec = nullptr;
  uint64_t next_seq = 0;
  uint64_t delivered =
      0;  // messages handed to this process's taps and subscribers (Delivery::index)
  std::atomic<uint64_t> count{0};
  std::vector<std::pair<NodeState*, int>> subs;
  std::vector<std::function<void(const MessagePtr&)>> taps;
  std::string transport = "in process";  // or: dds shared memory, dds udp
  std::string qos;                       // of a DDS topic, for the report
  std::vector<int> e2e_from, e2e_to;
  dds::Writer* writer = nullptr;  // read by another process on this host (or, without hosts, any)
  dds::Writer* net_writer =
      nullptr;  // read on another host: only the message's bytes go (EnvelopeVar)
};

struct EndToEndState {
  const EndToEndSpec* spec = nullptr;
  int from = -1;
  std::mutex mu;
  std::map<uint64_t, int64_t> pending;  // from-seq -> start (stamp_ns)
  Histogram latency;
  uint64_t count = 0, misses = 0, unanswered = 0;
};

}  // namespace executor_detail
using namespace executor_detail;  // NOLINT: the executor's own files only

struct NodeState {
  int index = 0;  // in the graph spec
  const OperatorSpec* spec = nullptr;
  const Contract* contract = nullptr;
  std::unique_ptr<Operator> op;
  Context ctx;
  std::vector<std::unique_ptr<InputState>> inputs;
  std::vector<int> out_topics;
  std::priority_queue<int64_t, std::vector<int64_t>, std::greater<>> timers;
  std::atomic<bool> ended{false};
  std::mutex mu;
  std::condition_variable cv, space_cv;
  std::thread thread;
  // Threaded mode, under mu: a thread is invoking the operator (its own worker, or a producer's
  // worker running it to completion, see Enqueue); its worker waits on cv with nothing to do.
  bool running = false, parked = false;
  // Taken over by a producer's worker and not yet started by it: that worker's list (Enqueue).
  const void* taken_by = nullptr;
  // Whether it may be run to completion at all: no input it feeds blocks when full. Then a
  // taken-over operator never waits on anyone while it runs; and no one waits on one taken over
  // and not yet started, since a queue that fills gives it back to its worker (Enqueue).
  bool inline_ok = false;
  // The operator's last handling time (steady ns), for the run-to-completion choice; unknown
  // (never run) counts as too long.
  std::atomic<int64_t> last_handling_ns{std::numeric_limits<int64_t>::max()};
  Histogram handling;
  uint64_t handled = 0, timer_calls = 0, errors = 0, budget_misses = 0;
  std::vector<msg::TraceHop> scratch;
  std::unique_ptr<InvocationEncoder> log;  // what it saw, when a capture is made
};

class ExecutorImpl {
 public:
  ExecutorImpl(const GraphSpec& spec, ExecutorOptions opt) : spec_(spec), opt_(std::move(opt)) {}
  // Messages from other processes are read in DDS's memory (a shared-memory chunk, a received
  // sample) until their last holder drops them: stop the readers' threads, drop every message the
  // operators and queues hold, and only then delete the DDS entities that own that memory.
  ~ExecutorImpl() {
    stopping_.store(true, std::memory_order_release);
    for (auto& r : readers_) r->Stop();
    nodes_.clear();
    readers_.clear();
    writers_.clear();
    participant_.reset();
  }

  Status Init(const Registry& reg);

  std::string HostOf(const std::string& process) const;
  std::string ProducerHost(const TopicSpec& t) const;  // the host its writer is on

  // Cyclone DDS for the topics that cross processes: a writer (a tap) for each made here and read
  // elsewhere, a reader feeding the local subscribers for each made elsewhere. Shared memory
  // between processes of one host when RouDi runs, else UDP; what each topic took is in the report.
  Status StartTransport();
  Status StartReaders();  // in Run, once every operator is open and running

  Status Tap(std::string_view topic, std::function<void(const MessagePtr&)> fn);

  Status Run();

  // ---- what each operator saw ----

  Status LogInvocations(std::function<void(const OperatorSpec&, std::vector<uint8_t>)> sink,
                        size_t batch_bytes);

  // On the operator's own thread: its log is its own, and a full batch goes to the sink from there.
  void Log(NodeState* n, const Invocation& inv);
  void FlushLogs();

  Status CallOpen(NodeState* n, int64_t now);
  Status CallClose(NodeState* n, int64_t now);

  // ---- driven by a capture (exact replay) ----

  Status Drive(const DriveSpec& d);

  void RequestStop() { stop_requested_.store(true, std::memory_order_relaxed); }

  // ---- the single-threaded loop ----

  void RunSingle();

  // The most downstream operator with a message waiting, so each frame goes all the way through.
  NodeState* NextReady();

  static int BestInput(NodeState* n);

  // Advances a virtual clock, or sleeps on the steady one; false if a stop came first.
  bool WaitUntil(int64_t t);

  // ---- the threaded mode ----

  void RunThreaded();

  // Run to completion (threaded mode). A message for an operator whose worker is parked, idle,
  // and whose handling is short is not handed over with a futex wake (10-60 µs on this machine,
  // bench/hop_bench) but run by the producing worker itself, right after the producer's own
  // invocation returns (so the producer's handling time and budget stay its own). An operator is
  // never run by two threads at once (`running`), its queue order is kept (the producer drains
  // the queue the same way the worker would), and a heavy operator (the segmentation, ~8 ms)
  // keeps its own thread so that a source is never held up by it.
  static constexpr int64_t kInlineMaxNs = 200'000;
  static thread_local std::vector<NodeState*>* t_deferred;

  void Worker(NodeState* n);

  // Pops the next message of input `port` (with `lk`, n->mu, held) and invokes the operator on it
  // with the lock released; returns with it released.
  void InvokeFrom(NodeState* n, int port, std::unique_lock<std::mutex>& lk);

  // The operators this worker took over from Enqueue: each runs here until its queues are empty
  // (which may take over more), then goes back to its own worker.
  void RunDeferred(std::vector<NodeState*>* deferred);

  // ---- invoking operators ----

  // `now` is what the operator's context says throughout (live: the clock when it was woken).
  void Invoke(NodeState* n, int port, MessagePtr msg, uint64_t index, int64_t now);

  void InvokeTimer(NodeState* n, int64_t now);

  void After(NodeState* n, const Status& st, int64_t steady_ns, int64_t clock_ns);

  // ---- publishing ----

  // A message built on the heap (or handed over whole): to this process's subscribers by reference,
  // and copied into a sample for another process's.
  void Publish(int topic, MessagePtr msg);

  // Emit of an operator: a message built in loaned shared memory is handed to DDS as it lies (no
  // copy for the other process); this process's own subscribers, if the topic has any, get a copy,
  // since the chunk belongs to the readers once written.
  void EmitBuilt(NodeState* n, int output, std::string_view type);

  void Deliver(int topic, MessagePtr msg);

  void Enqueue(NodeState* n, int port, const MessagePtr& msg, uint64_t arrival, uint64_t index,
               int64_t now);

  void ScheduleAt(NodeState* n, int64_t t);

  flatbuffers::Offset<msg::Header> MakeHeader(NodeState* n, int output, int64_t stamp_ns,
                                              const MessagePtr& cause, int cause_input);

  // ---- health and deadlines ----

  void PublishHealth(msg::Severity sev, const std::string& source, const std::string& what);

  void PublishMiss(msg::DeadlineKind kind, const std::string& name, const std::string& topic,
                   int64_t expected, int64_t actual, uint64_t count);

  // A source is an operator that reads nothing but feedback (no inputs, or only back edges: the
  // simulated user listens to the robot's questions, yet its stream is what drives the graph).
  static bool IsSource(const NodeState& n);

  bool AnySourceAlive() const;

  int64_t NextPeriodCheck() const;

  void CheckPeriods(int64_t now);

  void OnEndToEndFrom(EndToEndState& e, const MessageBuffer& m);

  void OnEndToEndTo(EndToEndState& e, const MessageBuffer& m);

  RunReport Report() const;

  const GraphSpec& spec_;
  ExecutorOptions opt_;
  Clock* clock_ = nullptr;
  bool threaded_ = false;
  std::string process_;
  int64_t duration_ns_ = 0;
  std::vector<std::unique_ptr<NodeState>> nodes_;  // topological order
  std::vector<TopicState> topics_;
  std::vector<EndToEndState> e2e_;
  Status readers_status_ = OkStatus();       // StartReaders' outcome: Run fails with it
  std::vector<int> remote_in_, remote_out_;  // topics crossing to or from other processes
  std::unique_ptr<dds::Participant> participant_;
  std::vector<std::unique_ptr<dds::Writer>> writers_;
  std::vector<std::unique_ptr<dds::Reader>> readers_;
  int deadline_topic_ = -1, health_topic_ = -1;
  std::atomic<bool> stop_requested_{false}, stopping_{false};
  std::atomic<int64_t> work_{0};
  std::atomic<uint64_t> arrival_{0};
  std::atomic<uint64_t> period_misses_{0}, budget_misses_{0}, end_to_end_misses_{0},
      liveliness_misses_{0};
  std::mutex health_mu_, monitor_mu_;
  flatbuffers::FlatBufferBuilder health_fbb_{256};
  std::map<std::string, uint64_t> health_shown_;
  uint64_t health_events_ = 0;
  int64_t wall_start_ = 0, wall_end_ = 0, clock_start_ = 0, clock_end_ = 0;
  std::string stop_reason_;
  std::function<void(const OperatorSpec&, std::vector<uint8_t>)> log_sink_;
  size_t log_batch_ = 4096;
};

}  // namespace deixis::graph
