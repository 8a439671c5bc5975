#include "graph/executor.h"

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
#include "graph/invocation_log.h"

namespace deixis::graph {
namespace {

int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

uint64_t Fnv1a(std::string_view s, uint64_t seed) {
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

std::string QosText(const TopicQos& q) {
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

}  // namespace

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

  Status Init(const Registry& reg) {
    // Large messages (a 512x424 depth frame is 424 KiB) would each be mmap'd by glibc and
    // munmap'd when the last reader drops them; every munmap shoots down TLBs on the other cores
    // and stalls them. Measured with bench/hop_bench: a threaded 512 KiB hop took 51 µs p50
    // against 11 µs for 64 B; with the heap reused it is flat. So keep big blocks on the heap.
    static std::once_flag malloc_tuned;
    std::call_once(malloc_tuned, [] {
      mallopt(M_MMAP_THRESHOLD, 64 << 20);
      mallopt(M_TRIM_THRESHOLD, 256 << 20);
    });
    clock_ = opt_.clock;
    if (clock_ == nullptr) return InvalidArgument("executor needs a clock");
    threaded_ = opt_.mode == ExecutorOptions::Mode::kThreaded;
    if (threaded_ && clock_->is_virtual())
      return InvalidArgument(
          "the threaded executor runs on the steady clock; use single mode "
          "with a virtual clock");
    // Which process.
    std::set<std::string> used;
    for (const auto& op : spec_.operators) used.insert(op.process);
    process_ = opt_.process;
    if (process_.empty()) {
      if (used.size() > 1)
        return InvalidArgument(fmt::format(
            "{} places operators in {} processes ({}): run one with --process P, or all of them "
            "with `deixis deploy`",
            spec_.file, used.size(), fmt::join(used, ", ")));
      process_ = used.empty() ? "" : *used.begin();
    } else if (used.count(process_) == 0) {
      return InvalidArgument(fmt::format("{} places no operator in process '{}' (processes: {})",
                                         spec_.file, process_, fmt::join(used, ", ")));
    }
    duration_ns_ = static_cast<int64_t>(
        (opt_.duration_s >= 0 ? opt_.duration_s : spec_.executor.duration_s) * 1e9);

    topics_ = std::vector<TopicState>(spec_.topics.size());
    for (size_t i = 0; i < spec_.topics.size(); ++i) topics_[i].spec = &spec_.topics[i];
    deadline_topic_ = spec_.TopicIndex(kDeadlineTopic);
    health_topic_ = spec_.TopicIndex(kHealthTopic);

    std::vector<int> node_of(spec_.operators.size(), -1);
    for (int gi : spec_.topo_order) {
      const OperatorSpec& os = spec_.operators[gi];
      if (os.process != process_) continue;
      auto n = std::make_unique<NodeState>();
      n->index = gi;
      n->spec = &os;
      n->contract = reg.Find(os.type);
      if (n->contract == nullptr)
        return NotFound(fmt::format("operator type '{}' not registered", os.type));
      if (opt_.make_operator) n->op = opt_.make_operator(os);
      if (n->op == nullptr) n->op = reg.Create(os.type, os.params);
      n->ctx.exec_ = this;
      n->ctx.node_ = n.get();
      n->ctx.rng_.seed(Fnv1a(os.name, spec_.executor.seed));
      for (const auto& out : os.outputs) n->out_topics.push_back(spec_.TopicIndex(out.topic));
      node_of[gi] = static_cast<int>(nodes_.size());
      nodes_.push_back(std::move(n));
    }
    for (auto& n : nodes_) {
      for (size_t k = 0; k < n->spec->inputs.size(); ++k) {
        const InputSpec& in = n->spec->inputs[k];
        int t = spec_.TopicIndex(in.topic);
        const TopicSpec& ts = spec_.topics[t];
        if (ts.producer >= 0 && node_of[ts.producer] < 0) {
          if (opt_.isolated) {
            // Driven by a capture: the topic's messages come from it, not from DDS.
          } else if (!threaded_)
            return FailedPrecondition(fmt::format(
                "input '{}.{}' reads topic '{}' from process '{}': a process fed by others needs "
                "the threaded "
                "executor (`executor: {{mode: threaded}}`, not --fast)",
                n->spec->name, in.port, in.topic, spec_.operators[ts.producer].process));
          if (std::find(remote_in_.begin(), remote_in_.end(), t) == remote_in_.end())
            remote_in_.push_back(t);
        }
        n->inputs.push_back(std::make_unique<InputState>(&in, t));
        topics_[t].subs.push_back({n.get(), static_cast<int>(k)});
      }
    }
    // Topics made here and read in another process.
    for (size_t t = 0; t < spec_.topics.size(); ++t) {
      const TopicSpec& ts = spec_.topics[t];
      if (ts.producer < 0 || node_of[ts.producer] < 0) continue;
      bool remote = false;
      for (const auto& op : spec_.operators)
        if (op.process != process_)
          for (const auto& in : op.inputs) remote |= in.topic == ts.name;
      if (remote) remote_out_.push_back(static_cast<int>(t));
    }
    if (opt_.isolated) {
      remote_in_.clear();
      remote_out_.clear();
    }
    if (!remote_in_.empty() || !remote_out_.empty()) DEIXIS_RETURN_IF_ERROR(StartTransport());
    e2e_ = std::vector<EndToEndState>(spec_.end_to_end.size());
    for (size_t i = 0; i < spec_.end_to_end.size(); ++i) {
      const EndToEndSpec& e = spec_.end_to_end[i];
      e2e_[i].spec = &e;
      e2e_[i].from = spec_.TopicIndex(e.from);
      topics_[e2e_[i].from].e2e_from.push_back(static_cast<int>(i));
      topics_[spec_.TopicIndex(e.to)].e2e_to.push_back(static_cast<int>(i));
    }
    return OkStatus();
  }

  std::string HostOf(const std::string& process) const {
    for (const auto& p : spec_.processes)
      if (p.name == process) return p.host;
    return "";
  }

  // Cyclone DDS for the topics that cross processes: a writer (a tap) for each made here and read
  // elsewhere, a reader feeding the local subscribers for each made elsewhere. Shared memory
  // between processes of one host when RouDi runs, else UDP; what each topic took is in the report.
  Status StartTransport() {
    dds::Options o;
    o.domain = spec_.transport.domain;
    o.system = spec_.transport.system;
    o.multicast = spec_.transport.multicast;
    o.shared_memory = spec_.transport.shared_memory;
    o.roudi_config = spec_.transport.roudi_config;
    const std::string host = HostOf(process_);
    if (!spec_.transport.security
             .empty()) {  // the folder `deixis keys` made: this process's identity in it
      const std::string dir = spec_.transport.security, who = dir + "/" + process_;
      o.security = {dir + "/ca.pem", who + "/identity.pem", who + "/identity_key.pem",
                    dir + "/governance.p7s", dir + "/permissions.p7s"};
    }
    for (const auto& h : spec_.hosts) {
      if (h.name == host) o.address = h.address;
      if (std::find(o.peers.begin(), o.peers.end(), h.address) == o.peers.end())
        o.peers.push_back(h.address);
    }
    std::string warning;
    DEIXIS_RETURN_IF_ERROR(dds::Participant::Create(o, &participant_, &warning));
    if (!warning.empty()) std::fprintf(stderr, "deixis: %s\n", warning.c_str());
    for (int t : remote_out_) {
      const TopicSpec& ts = spec_.topics[t];
      const TopicQos qos = spec_.transport.QosOf(ts.name, ts.type);
      // The path follows the placement: the fixed-size envelope to readers on this host (in shared
      // memory when loans are there), the variable-size one over UDP to readers on other hosts.
      bool same_host = false, other_host = false;
      for (const auto& op : spec_.operators)
        if (op.process != process_)
          for (const auto& in : op.inputs)
            if (in.topic == ts.name) (HostOf(op.process) == host ? same_host : other_host) = true;
      bool shm = false;
      if (same_host) {
        std::unique_ptr<dds::Writer> w;
        std::string too_big;
        DEIXIS_RETURN_IF_ERROR(
            participant_->CreateWriter(ts.name, dds::MaxMessageBytes(ts.type), &w, qos, &too_big));
        if (!too_big.empty()) std::fprintf(stderr, "deixis: %s\n", too_big.c_str());
        shm = w->zero_copy();
        topics_[t].writer = w.get();
        writers_.push_back(std::move(w));
      }
      if (other_host) {
        std::unique_ptr<dds::Writer> w;
        DEIXIS_RETURN_IF_ERROR(participant_->CreateWriter(ts.name, dds::MaxMessageBytes(ts.type),
                                                          &w, qos, nullptr, true));
        topics_[t].net_writer = w.get();
        writers_.push_back(std::move(w));
      }
      topics_[t].transport = shm && other_host ? "dds shared memory + udp"
                             : shm             ? "dds shared memory"
                                               : "dds udp";
      topics_[t].qos = QosText(qos);
    }
    for (int t : remote_in_) {
      const TopicSpec& ts = spec_.topics[t];
      std::unique_ptr<dds::Reader> r;
      const TopicQos qos = spec_.transport.QosOf(ts.name, ts.type);
      // Delivered on DDS's own thread as it arrives (one wake-up less), unless a subscriber's
      // queue may block (policy block): then on a thread of the reader's, which may wait.
      bool may_block = false;
      for (const auto& [node, port] : topics_[t].subs)
        may_block |= node->inputs[port]->spec->policy == QueuePolicy::kBlock;
      DEIXIS_RETURN_IF_ERROR(participant_->CreateReader(
          ts.name, dds::MaxMessageBytes(ts.type),
          [this, t, type = ts.type, name = ts.name](dds::Received in) {
            if (stopping_.load(std::memory_order_acquire)) return;
            // Verified and read in place: the subscribers get the chunk (or received sample)
            // itself.
            MessagePtr m;
            if (Status st = MessageFromView(type, in.data, in.size, std::move(in.hold), &m);
                !st.ok()) {
              PublishHealth(msg::Severity::Warning, "transport",
                            fmt::format("topic {}: a message from another process was dropped: {}",
                                        name, st.message()));
              return;
            }
            Publish(t, std::move(m));
          },
          &r,
          [this, name = ts.name](bool alive) {
            // A lost peer: the same counters and messages as a missed deadline in one process.
            if (alive) {
              PublishHealth(msg::Severity::Info, "transport",
                            fmt::format("topic {}: its writer in another process is back", name));
              return;
            }
            const uint64_t n = liveliness_misses_.fetch_add(1) + 1;
            PublishMiss(msg::DeadlineKind::Liveliness, "transport", name, 2'000'000'000,
                        clock_->NowNs(), n);
            PublishHealth(
                msg::Severity::Warning, "transport",
                fmt::format(
                    "topic {}: its writer in another process is lost (DDS liveliness, 2 s lease)",
                    name));
          },
          qos, !may_block, HostOf(spec_.operators[ts.producer].process) != host));
      topics_[t].transport = r->zero_copy() && HostOf(spec_.operators[ts.producer].process) == host
                                 ? "dds shared memory"
                                 : "dds udp";
      topics_[t].qos = QosText(qos);
      readers_.push_back(std::move(r));
    }
    return OkStatus();
  }

  Status Tap(std::string_view topic, std::function<void(const MessagePtr&)> fn) {
    int t = spec_.TopicIndex(topic);
    if (t < 0) return NotFound(fmt::format("no topic '{}'", topic));
    topics_[t].taps.push_back(std::move(fn));
    return OkStatus();
  }

  Status Run() {
    wall_start_ = SteadyNs();
    // Consumers first, sources last: a source starts its stream (reads the clock for its first
    // frame) only once everything downstream is ready, so a slow Open (the gesture models are
    // rebuilt from recordings) never makes a live source's first frames pile up and drop.
    for (size_t i = nodes_.size(); i-- > 0;) {
      NodeState& n = *nodes_[i];
      Status st = CallOpen(&n, clock_->NowNs());
      if (!st.ok()) {
        // Close what was opened, in reverse, so that nothing is left half set up.
        for (size_t k = i + 1; k < nodes_.size(); ++k) (void)nodes_[k]->op->Close(nodes_[k]->ctx);
        stop_reason_ = fmt::format("error: {} failed to open: {}", n.spec->name, st.message());
        wall_end_ = SteadyNs();
        return FailedPrecondition(
            fmt::format("operator '{}' failed to open: {}", n.spec->name, st.message()));
      }
    }
    clock_start_ = clock_->NowNs();
    for (auto& n : nodes_)
      for (auto& in : n->inputs) {
        in->last_arrival.store(clock_start_);
        in->next_check = clock_start_ + in->spec->period_ns;
      }
    if (threaded_)
      RunThreaded();
    else
      RunSingle();
    Status first = OkStatus();
    for (auto& n : nodes_) {
      Status st = CallClose(n.get(), clock_->NowNs());
      if (!st.ok() && first.ok())
        first =
            Internal(fmt::format("operator '{}' failed to close: {}", n->spec->name, st.message()));
    }
    FlushLogs();
    clock_end_ = clock_->NowNs();
    wall_end_ = SteadyNs();
    return first;
  }

  // ---- what each operator saw ----

  Status LogInvocations(std::function<void(const OperatorSpec&, std::vector<uint8_t>)> sink,
                        size_t batch_bytes) {
    log_sink_ = std::move(sink);
    log_batch_ = std::max<size_t>(batch_bytes, 16);
    for (auto& n : nodes_) n->log = std::make_unique<InvocationEncoder>(n->inputs.size());
    return OkStatus();
  }

  // On the operator's own thread: its log is its own, and a full batch goes to the sink from there.
  void Log(NodeState* n, const Invocation& inv) {
    if (n->log == nullptr) return;
    n->log->Add(inv);
    if (n->log->bytes() >= log_batch_) log_sink_(*n->spec, n->log->Take());
  }
  void FlushLogs() {
    for (auto& n : nodes_)
      if (n->log != nullptr && n->log->entries() > 0) log_sink_(*n->spec, n->log->Take());
  }

  Status CallOpen(NodeState* n, int64_t now) {
    n->ctx.now_ns_ = now;
    Log(n, {InvocationKind::kOpen, -1, 0, now});
    return n->op->Open(n->ctx);
  }
  Status CallClose(NodeState* n, int64_t now) {
    n->ctx.now_ns_ = now;
    Log(n, {InvocationKind::kClose, -1, 0, now});
    return n->op->Close(n->ctx);
  }

  // ---- driven by a capture (exact replay) ----

  Status Drive(const DriveSpec& d) {
    if (!opt_.isolated)
      return FailedPrecondition("Executor::Drive needs an executor made with `isolated`");
    wall_start_ = SteadyNs();
    clock_start_ = clock_->NowNs();
    std::vector<std::pair<NodeState*, const std::vector<Invocation>*>> driven;
    for (auto& n : nodes_) {
      if (IsSource(*n)) continue;  // its outputs are the capture's
      auto it = d.logs.find(n->spec->name);
      if (it == d.logs.end())
        return FailedPrecondition(
            fmt::format("no invocation log for operator '{}'", n->spec->name));
      const auto& log = it->second;
      if (log.empty() || log.front().kind != InvocationKind::kOpen)
        return DataLoss(fmt::format(
            "the invocation log of operator '{}' does not begin with its Open", n->spec->name));
      driven.push_back({n.get(), &log});
    }
    // Opened as a run opens them (consumers first), each at its recorded time.
    for (size_t i = driven.size(); i-- > 0;) {
      auto [n, log] = driven[i];
      if (d.before) d.before(*n->spec, 0);
      n->ctx.now_ns_ = log->front().now_ns;
      Status st = n->op->Open(n->ctx);
      if (!st.ok()) {
        for (size_t k = i + 1; k < driven.size(); ++k)
          (void)driven[k].first->op->Close(driven[k].first->ctx);
        return FailedPrecondition(
            fmt::format("operator '{}' failed to open: {}", n->spec->name, st.message()));
      }
    }
    // Each operator on its own: its inputs are the captured messages, so the order among
    // operators does not matter; within one, its recorded order is the order.
    Status first = OkStatus();
    for (auto [n, log] : driven) {
      bool closed = false;
      for (size_t e = 1; e < log->size() && first.ok(); ++e) {
        const Invocation& inv = (*log)[e];
        if (closed) {
          first = DataLoss(
              fmt::format("the invocation log of operator '{}' goes on after its Close (entry {})",
                          n->spec->name, e));
          break;
        }
        if (d.before) d.before(*n->spec, e);
        switch (inv.kind) {
          case InvocationKind::kInput: {
            const int topic = n->inputs[inv.port]->topic;
            MessagePtr m = d.message(topic, inv.index);
            if (m == nullptr) {
              first =
                  NotFound(fmt::format("operator '{}' invocation {} reads message #{} of topic "
                                       "'{}', which the capture does not hold (record "
                                       "every topic an operator reads: no `record: topics`)",
                                       n->spec->name, e, inv.index, spec_.topics[topic].name));
              break;
            }
            Invoke(n, inv.port, std::move(m), inv.index, inv.now_ns);
            break;
          }
          case InvocationKind::kTimer:
            InvokeTimer(n, inv.now_ns);
            break;
          case InvocationKind::kClose: {
            n->ctx.now_ns_ = inv.now_ns;
            Status st = n->op->Close(n->ctx);
            if (!st.ok())
              first = Internal(
                  fmt::format("operator '{}' failed to close: {}", n->spec->name, st.message()));
            closed = true;
            break;
          }
          case InvocationKind::kOpen:
            first = DataLoss(fmt::format(
                "the invocation log of operator '{}' opens it twice (entry {})", n->spec->name, e));
            break;
        }
      }
      // A capture cut short (a crash, a kill) has no Close: the operator is closed where its log
      // ends.
      if (!closed) {
        n->ctx.now_ns_ = log->back().now_ns;
        (void)n->op->Close(n->ctx);
      }
      // After a failure the rest are only closed (their loops do not start).
    }
    clock_end_ = clock_->NowNs();
    wall_end_ = SteadyNs();
    stop_reason_ = first.ok() ? "invocation logs replayed" : "error: " + first.message();
    return first;
  }

  void RequestStop() { stop_requested_.store(true, std::memory_order_relaxed); }

  // ---- the single-threaded loop ----

  void RunSingle() {
    for (;;) {
      if (stop_requested_.load(std::memory_order_relaxed)) {
        stop_reason_ = "stop requested";
        return;
      }
      if (NodeState* n = NextReady()) {
        int port = BestInput(n);
        Delivery d = n->inputs[port]->q.Pop();
        Invoke(n, port, std::move(d.msg), d.index, clock_->NowNs());
        continue;
      }
      int64_t t_timer = INT64_MAX;
      for (auto& n : nodes_)
        if (!n->timers.empty()) t_timer = std::min(t_timer, n->timers.top());
      if (t_timer == INT64_MAX) {
        stop_reason_ = "sources ended";
        return;
      }
      int64_t t_watch = NextPeriodCheck();
      int64_t t = std::min(t_timer, t_watch);
      if (duration_ns_ > 0 && t > clock_start_ + duration_ns_) {
        if (clock_->is_virtual())
          static_cast<VirtualClock*>(clock_)->AdvanceTo(clock_start_ + duration_ns_);
        stop_reason_ = "duration";
        return;
      }
      if (!WaitUntil(t)) continue;  // interrupted by a stop request
      int64_t now = clock_->NowNs();
      CheckPeriods(now);
      for (auto& n : nodes_) {
        if (!n->timers.empty() && n->timers.top() <= now) {
          n->timers.pop();
          InvokeTimer(n.get(), clock_->NowNs());
          break;  // deliver what it produced before the next timer
        }
      }
    }
  }

  // The most downstream operator with a message waiting, so each frame goes all the way through.
  NodeState* NextReady() {
    for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it)
      if (BestInput(it->get()) >= 0) return it->get();
    return nullptr;
  }

  static int BestInput(NodeState* n) {
    int best = -1;
    for (size_t i = 0; i < n->inputs.size(); ++i) {
      const Ring& q = n->inputs[i]->q;
      if (!q.empty() && (best < 0 || q.front().arrival < n->inputs[best]->q.front().arrival))
        best = static_cast<int>(i);
    }
    return best;
  }

  // Advances a virtual clock, or sleeps on the steady one; false if a stop came first.
  bool WaitUntil(int64_t t) {
    if (clock_->is_virtual()) {
      static_cast<VirtualClock*>(clock_)->AdvanceTo(t);
      return true;
    }
    for (;;) {
      if (stop_requested_.load(std::memory_order_relaxed)) return false;
      int64_t now = clock_->NowNs();
      if (now >= t) return true;
      std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<int64_t>(t - now, 20'000'000)));
    }
  }

  // ---- the threaded mode ----

  void RunThreaded() {
    for (auto& n : nodes_) {
      n->inline_ok = true;
      for (int topic : n->out_topics)
        for (auto& [sub, port] : topics_[topic].subs)
          if (sub->inputs[port]->spec->policy == QueuePolicy::kBlock) n->inline_ok = false;
    }
    for (auto& n : nodes_) n->thread = std::thread([this, p = n.get()] { Worker(p); });
    for (;;) {
      if (stop_requested_.load(std::memory_order_relaxed)) {
        stop_reason_ = "stop requested";
        break;
      }
      // A process fed by others runs until it is stopped (or its duration): its inputs may come at
      // any time.
      if (remote_in_.empty() && work_.load(std::memory_order_acquire) == 0) {
        stop_reason_ = "sources ended";
        break;
      }
      int64_t now = clock_->NowNs();
      if (duration_ns_ > 0 && now >= clock_start_ + duration_ns_) {
        stop_reason_ = "duration";
        break;
      }
      {
        std::lock_guard<std::mutex> lk(monitor_mu_);
        CheckPeriods(now);
      }
      int64_t wake = std::min(NextPeriodCheck(), now + 5'000'000);
      if (wake > now) std::this_thread::sleep_for(std::chrono::nanoseconds(wake - now));
    }
    stopping_.store(true, std::memory_order_release);
    for (auto& n : nodes_) {
      std::lock_guard<std::mutex> lk(n->mu);
      n->cv.notify_all();
      n->space_cv.notify_all();
    }
    readers_.clear();  // their threads publish into the graph: gone before the workers
    for (auto& n : nodes_) n->thread.join();
  }

  // Run to completion (threaded mode). A message for an operator whose worker is parked, idle,
  // and whose handling is short is not handed over with a futex wake (10-60 µs on this machine,
  // bench/hop_bench) but run by the producing worker itself, right after the producer's own
  // invocation returns (so the producer's handling time and budget stay its own). An operator is
  // never run by two threads at once (`running`), its queue order is kept (the producer drains
  // the queue the same way the worker would), and a heavy operator (the segmentation, ~8 ms)
  // keeps its own thread so that a source is never held up by it.
  static constexpr int64_t kInlineMaxNs = 200'000;
  static thread_local std::vector<NodeState*>* t_deferred;

  void Worker(NodeState* n) {
    std::vector<NodeState*> deferred;
    t_deferred = &deferred;
    std::unique_lock<std::mutex> lk(n->mu);
    while (!stopping_.load(std::memory_order_acquire)) {
      if (n->running) {  // a producer's worker runs it to completion
        n->cv.wait_for(lk, std::chrono::milliseconds(50));
        continue;
      }
      int port = BestInput(n);
      if (port >= 0) {
        n->running = true;
        InvokeFrom(n, port, lk);
        RunDeferred(&deferred);
        lk.lock();
        n->running = false;
        continue;
      }
      if (!n->timers.empty()) {
        int64_t t = n->timers.top(), now = clock_->NowNs();
        if (t <= now) {
          n->timers.pop();
          n->running = true;
          lk.unlock();
          InvokeTimer(n, clock_->NowNs());
          work_.fetch_sub(1, std::memory_order_acq_rel);
          RunDeferred(&deferred);
          lk.lock();
          n->running = false;
          continue;
        }
        n->parked = true;
        n->cv.wait_for(lk, std::chrono::nanoseconds(std::min<int64_t>(t - now, 50'000'000)));
      } else {
        n->parked = true;
        n->cv.wait_for(lk, std::chrono::milliseconds(50));
      }
      n->parked = false;
    }
    t_deferred = nullptr;
  }

  // Pops the next message of input `port` (with `lk`, n->mu, held) and invokes the operator on it
  // with the lock released; returns with it released.
  void InvokeFrom(NodeState* n, int port, std::unique_lock<std::mutex>& lk) {
    Delivery d = n->inputs[port]->q.Pop();
    lk.unlock();
    n->space_cv.notify_all();
    Invoke(n, port, std::move(d.msg), d.index, clock_->NowNs());
    work_.fetch_sub(1, std::memory_order_acq_rel);
  }

  // The operators this worker took over from Enqueue: each runs here until its queues are empty
  // (which may take over more), then goes back to its own worker.
  void RunDeferred(std::vector<NodeState*>* deferred) {
    for (size_t k = 0; k < deferred->size(); ++k) {
      NodeState* c = (*deferred)[k];
      std::unique_lock<std::mutex> lk(c->mu);
      if (c->taken_by != deferred) continue;  // given back to its worker since (see Enqueue)
      c->taken_by = nullptr;
      for (;;) {
        const int port = stopping_.load(std::memory_order_acquire) ? -1 : BestInput(c);
        if (port < 0) break;
        InvokeFrom(c, port, lk);
        lk.lock();
      }
      c->running = false;
      lk.unlock();
      c->cv.notify_one();  // its worker sees to its timers (and to a stop)
    }
    deferred->clear();
  }

  // ---- invoking operators ----

  // `now` is what the operator's context says throughout (live: the clock when it was woken).
  void Invoke(NodeState* n, int port, MessagePtr msg, uint64_t index, int64_t now) {
    Context& ctx = n->ctx;
    ctx.input_index_ = port;
    ctx.input_ = std::move(msg);
    ctx.received_ns_ = now;
    ctx.now_ns_ = now;
    Log(n, {InvocationKind::kInput, port, index, now});
    const int64_t s0 = SteadyNs(), c0 = ctx.received_ns_;
    Status st = n->op->Process(ctx);
    ctx.ClearBuilders();
    const int64_t s1 = SteadyNs(), c1 = clock_->NowNs();
    ctx.input_.reset();
    ctx.input_index_ = -1;
    ++n->handled;
    n->last_handling_ns.store(s1 - s0, std::memory_order_relaxed);
    After(n, st, s1 - s0, c1 - c0);
  }

  void InvokeTimer(NodeState* n, int64_t now) {
    Context& ctx = n->ctx;
    ctx.received_ns_ = now;
    ctx.now_ns_ = now;
    Log(n, {InvocationKind::kTimer, -1, 0, now});
    const int64_t s0 = SteadyNs(), c0 = ctx.received_ns_;
    Status st = n->op->OnTimer(ctx);
    ctx.ClearBuilders();
    const int64_t s1 = SteadyNs(), c1 = clock_->NowNs();
    ++n->timer_calls;
    if (st.end_of_stream()) {
      n->ended = true;
      std::unique_lock<std::mutex> lk(n->mu, std::defer_lock);
      if (threaded_) lk.lock();
      while (!n->timers.empty()) {
        n->timers.pop();
        work_.fetch_sub(1, std::memory_order_acq_rel);
      }
    }
    After(n, st, s1 - s0, c1 - c0);
  }

  void After(NodeState* n, const Status& st, int64_t steady_ns, int64_t clock_ns) {
    n->handling.Add(steady_ns);
    if (!st.ok() && !st.end_of_stream()) {
      ++n->errors;
      PublishHealth(msg::Severity::Error, n->spec->name, st.message());
    }
    if (n->spec->budget_ns > 0 && clock_ns > n->spec->budget_ns) {
      ++n->budget_misses;
      budget_misses_.fetch_add(1);
      PublishMiss(msg::DeadlineKind::Budget, n->spec->name, "", n->spec->budget_ns, clock_ns,
                  n->budget_misses);
    }
  }

  // ---- publishing ----

  // A message built on the heap (or handed over whole): to this process's subscribers by reference,
  // and copied into a sample for another process's.
  void Publish(int topic, MessagePtr msg) {
    TopicState& t = topics_[topic];
    for (dds::Writer* w : {t.writer, t.net_writer})
      if (w != nullptr)
        if (Status st = w->Write(msg->data(), msg->size()); !st.ok())
          PublishHealth(msg::Severity::Error, "transport", st.message());
    Deliver(topic, std::move(msg));
  }

  // Emit of an operator: a message built in loaned shared memory is handed to DDS as it lies (no
  // copy for the other process); this process's own subscribers, if the topic has any, get a copy,
  // since the chunk belongs to the readers once written.
  void EmitBuilt(NodeState* n, int output, std::string_view type) {
    const int topic = n->out_topics[output];
    flatbuffers::FlatBufferBuilder& fbb = *n->ctx.builders_[output];
    auto* loan = static_cast<LoanAllocator*>(n->ctx.allocators_[output].get());
    if (loan == nullptr) {
      Publish(topic, std::make_shared<const MessageBuffer>(type, fbb.Release()));
      return;
    }
    TopicState& t = topics_[topic];
    const uint8_t* data = fbb.GetBufferPointer();
    const size_t size = fbb.GetSize();
    MessagePtr local;
    if (!t.subs.empty() || !t.taps.empty() || !t.e2e_from.empty() || !t.e2e_to.empty())
      local = std::make_shared<const MessageBuffer>(type, std::vector<uint8_t>(data, data + size));
    Status st = OkStatus();
    if (t.net_writer != nullptr)
      st = t.net_writer->Write(data, size);  // before the chunk is handed over
    if (!st.ok()) PublishHealth(msg::Severity::Error, "transport", st.message());
    if (loan->Holds(data, size)) {
      st = t.writer->Publish(size);
      fbb.Reset();  // lets go of the chunk; the next message gets a new loan
      loan->Published();
    } else {  // it outgrew the loan: Write refuses it with the sizes
      st = t.writer->Write(data, size);
      fbb.Reset();
      loan->Published();
    }
    if (!st.ok()) PublishHealth(msg::Severity::Error, "transport", st.message());
    if (local != nullptr) {
      Deliver(topic, std::move(local));
    } else {
      ++t.next_seq;
      t.count.fetch_add(1, std::memory_order_relaxed);
    }
  }

  void Deliver(int topic, MessagePtr msg) {
    TopicState& t = topics_[topic];
    ++t.next_seq;
    const uint64_t index =
        t.delivered++;  // one thread delivers a topic: its producer's, or its reader's
    t.count.fetch_add(1, std::memory_order_relaxed);
    for (auto& tap : t.taps) tap(msg);
    if (opt_.isolated) return;  // driven by a capture: every input comes from it
    for (int e : t.e2e_from) OnEndToEndFrom(e2e_[e], *msg);
    for (int e : t.e2e_to) OnEndToEndTo(e2e_[e], *msg);
    const uint64_t arrival = arrival_.fetch_add(1, std::memory_order_relaxed);
    const int64_t now = clock_->NowNs();
    for (auto& [node, port] : t.subs) Enqueue(node, port, msg, arrival, index, now);
  }

  void Enqueue(NodeState* n, int port, const MessagePtr& msg, uint64_t arrival, uint64_t index,
               int64_t now) {
    InputState& in = *n->inputs[port];
    in.last_arrival.store(now, std::memory_order_relaxed);
    if (!threaded_) {
      if (in.q.full() && in.spec->policy == QueuePolicy::kKeepLast) {
        in.q.Pop();
        ++in.drops;
      }
      in.q.Push({msg, arrival, index});
      return;
    }
    std::unique_lock<std::mutex> lk(n->mu);
    if (in.q.full()) {
      if (in.spec->policy == QueuePolicy::kKeepLast) {
        in.q.Pop();
        ++in.drops;
        work_.fetch_sub(1, std::memory_order_acq_rel);
      } else {
        while (in.q.full() && !stopping_.load(std::memory_order_acquire))
          n->space_cv.wait_for(lk, std::chrono::milliseconds(50));
        if (stopping_.load(std::memory_order_acquire)) return;
      }
    }
    in.q.Push({msg, arrival, index});
    work_.fetch_add(1, std::memory_order_acq_rel);
    if (n->taken_by != nullptr && in.q.full()) {
      // A burst fills its queue before the worker that took it over has started it: it goes back
      // to its own worker, which drains it meanwhile (as without the take-over; nothing dropped
      // that would not have been).
      n->taken_by = nullptr;
      n->running = false;
    } else if (t_deferred != nullptr && opt_.run_to_completion && n->inline_ok && n->parked &&
               !n->running && n->last_handling_ns.load(std::memory_order_relaxed) <= kInlineMaxNs &&
               !stopping_.load(std::memory_order_acquire)) {
      n->running = true;  // taken over: this worker runs it once its own invocation returns
      n->taken_by = t_deferred;
      t_deferred->push_back(n);
      return;
    }
    lk.unlock();
    n->cv.notify_one();
  }

  void ScheduleAt(NodeState* n, int64_t t) {
    if (n->ended) return;
    std::unique_lock<std::mutex> lk(n->mu, std::defer_lock);
    if (threaded_) lk.lock();
    n->timers.push(t);
    work_.fetch_add(1, std::memory_order_acq_rel);
    if (threaded_) {
      lk.unlock();
      n->cv.notify_one();
    }
  }

  flatbuffers::Offset<msg::Header> MakeHeader(NodeState* n, int output, int64_t stamp_ns,
                                              const MessagePtr& cause, int cause_input) {
    Context& ctx = n->ctx;
    auto& fbb = ctx.BuilderFor(output);
    // The hop's "received" time: when the cause was handed over if it is the current input.
    const int64_t received = cause == ctx.input_ ? ctx.received_ns_ : clock_->NowNs();
    const TopicState& out = topics_[n->out_topics[output]];
    int64_t origin = stamp_ns;
    flatbuffers::Offset<flatbuffers::Vector<const msg::TraceHop*>> trace = 0;
    if (spec_.executor.trace) {
      auto& hops = n->scratch;
      hops.clear();
      const int64_t now = clock_->NowNs();
      if (cause != nullptr && cause_input >= 0 &&
          cause_input < static_cast<int>(n->inputs.size())) {
        const msg::Header* h = cause->header();
        if (h != nullptr) {
          origin = h->origin_ns();
          if (h->trace() != nullptr) {
            size_t total = h->trace()->size(),
                   skip = total >= kMaxTraceHops ? total - kMaxTraceHops + 1 : 0;
            for (size_t i = skip; i < total; ++i) hops.push_back(*h->trace()->Get(i));
          }
        }
        hops.emplace_back(static_cast<uint16_t>(n->index),
                          static_cast<uint16_t>(n->inputs[cause_input]->topic), h ? h->seq() : 0,
                          received, now);
      } else {
        hops.emplace_back(static_cast<uint16_t>(n->index), kNoTopic, 0, ctx.received_ns_, now);
      }
      trace = fbb.CreateVectorOfStructs(hops.data(), hops.size());
    } else if (cause != nullptr && cause->header() != nullptr) {
      origin = cause->header()->origin_ns();
    }
    return msg::CreateHeader(fbb, out.next_seq, stamp_ns, origin, trace);
  }

  // ---- health and deadlines ----

  void PublishHealth(msg::Severity sev, const std::string& source, const std::string& what) {
    std::lock_guard<std::mutex> lk(health_mu_);
    ++health_events_;
    uint64_t& shown = health_shown_[source];
    if (!opt_.quiet && (shown < 10 || shown % 1000 == 0))
      std::fprintf(stderr, "[health] %s: %s%s\n", source.c_str(), what.c_str(),
                   shown == 9 ? " (further events from it are counted, not all shown)" : "");
    ++shown;
    flatbuffers::FlatBufferBuilder& fbb = health_fbb_;
    const int64_t now = clock_->NowNs();
    auto hdr = msg::CreateHeader(fbb, topics_[health_topic_].next_seq, now, now);
    auto ev = msg::CreateHealthEventDirect(fbb, hdr, sev, source.c_str(), what.c_str());
    fbb.Finish(ev);
    Publish(health_topic_, std::make_shared<const MessageBuffer>(msg::TypeName<msg::HealthEvent>(),
                                                                 fbb.Release()));
  }

  void PublishMiss(msg::DeadlineKind kind, const std::string& name, const std::string& topic,
                   int64_t expected, int64_t actual, uint64_t count) {
    std::lock_guard<std::mutex> lk(health_mu_);
    flatbuffers::FlatBufferBuilder& fbb = health_fbb_;
    const int64_t now = clock_->NowNs();
    auto hdr = msg::CreateHeader(fbb, topics_[deadline_topic_].next_seq, now, now);
    auto m = msg::CreateDeadlineMissDirect(fbb, hdr, kind, name.c_str(), topic.c_str(), expected,
                                           actual, count);
    fbb.Finish(m);
    Publish(deadline_topic_, std::make_shared<const MessageBuffer>(
                                 msg::TypeName<msg::DeadlineMiss>(), fbb.Release()));
  }

  // A source is an operator that reads nothing but feedback (no inputs, or only back edges: the
  // simulated user listens to the robot's questions, yet its stream is what drives the graph).
  static bool IsSource(const NodeState& n) {
    for (const auto& in : n.spec->inputs)
      if (!in.back_edge) return false;
    return true;
  }

  bool AnySourceAlive() const {
    bool any_source = false;
    for (const auto& n : nodes_)
      if (IsSource(*n)) {
        any_source = true;
        if (!n->ended) return true;
      }
    return !any_source;
  }

  int64_t NextPeriodCheck() const {
    if (!AnySourceAlive()) return INT64_MAX;
    int64_t t = INT64_MAX;
    for (const auto& n : nodes_)
      for (const auto& in : n->inputs)
        if (in->spec->period_ns > 0) {
          int64_t c = std::max(in->next_check, in->last_arrival.load(std::memory_order_relaxed) +
                                                   in->spec->period_ns);
          t = std::min(t, c + 1);  // a miss is a gap strictly longer than the period
        }
    return t;
  }

  void CheckPeriods(int64_t now) {
    // Once every source has ended its stream, silence is expected, not a missed period.
    if (!AnySourceAlive()) return;
    for (auto& n : nodes_)
      for (auto& in : n->inputs) {
        const int64_t period = in->spec->period_ns;
        if (period <= 0) continue;
        const int64_t last = in->last_arrival.load(std::memory_order_relaxed);
        in->next_check = std::max(in->next_check, last + period);
        if (now > in->next_check) {
          ++in->misses;
          period_misses_.fetch_add(1);
          PublishMiss(msg::DeadlineKind::Period, n->spec->name + "." + in->spec->port,
                      in->spec->topic, period, now - last, in->misses);
          // One miss per period of silence.
          while (in->next_check < now) in->next_check += period;
        }
      }
  }

  void OnEndToEndFrom(EndToEndState& e, const MessageBuffer& m) {
    const msg::Header* h = m.header();
    if (h == nullptr) return;
    std::lock_guard<std::mutex> lk(e.mu);
    const int64_t now = clock_->NowNs();
    const int64_t horizon = std::max<int64_t>(10'000'000'000, 20 * e.spec->budget_ns);
    for (auto it = e.pending.begin(); it != e.pending.end();) {
      if (it->second < now - horizon) {
        ++e.unanswered;
        it = e.pending.erase(it);
      } else {
        ++it;
      }
    }
    e.pending[h->seq()] = h->stamp_ns();
  }

  void OnEndToEndTo(EndToEndState& e, const MessageBuffer& m) {
    const msg::Header* h = m.header();
    if (h == nullptr || h->trace() == nullptr) return;
    int64_t latency = -1;
    uint64_t misses = 0;
    {
      std::lock_guard<std::mutex> lk(e.mu);
      for (const msg::TraceHop* hop : *h->trace()) {
        if (hop->topic() != e.from) continue;
        auto it = e.pending.find(hop->input_seq());
        if (it == e.pending.end()) continue;
        latency = clock_->NowNs() - it->second;
        e.pending.erase(it);
        e.latency.Add(latency);
        ++e.count;
        if (latency > e.spec->budget_ns) misses = ++e.misses;
        break;
      }
    }
    if (misses > 0) {
      end_to_end_misses_.fetch_add(1);
      PublishMiss(msg::DeadlineKind::EndToEnd, e.spec->name, e.spec->to, e.spec->budget_ns, latency,
                  misses);
    }
  }

  RunReport Report() const {
    RunReport r;
    r.profile = spec_.file;
    r.process = process_;
    r.mode = threaded_ ? "threaded" : "single";
    r.virtual_clock = clock_->is_virtual();
    r.wall_time_s = (wall_end_ - wall_start_) / 1e9;
    r.clock_time_s = (clock_end_ - clock_start_) / 1e9;
    for (const auto& t : topics_) {
      TopicReport tr{t.spec->name, t.spec->type, t.count.load(), 0, t.transport, t.qos};
      for (const auto& [node, port] : t.subs) tr.drops += node->inputs[port]->drops;
      r.topics.push_back(tr);
    }
    for (const auto& n : nodes_) {
      OperatorReport o{n->spec->name, n->spec->type, n->handled, n->timer_calls, n->errors};
      for (const auto& in : n->inputs) o.drops += in->drops;
      o.p50_ns = n->handling.Quantile(0.5);
      o.p99_ns = n->handling.Quantile(0.99);
      o.max_ns = n->handling.max();
      r.operators.push_back(o);
    }
    r.period_misses = period_misses_.load();
    r.budget_misses = budget_misses_.load();
    r.end_to_end_misses = end_to_end_misses_.load();
    r.liveliness_misses = liveliness_misses_.load();
    for (const auto& e : e2e_) {
      EndToEndReport er{e.spec->name,
                        e.spec->from,
                        e.spec->to,
                        e.spec->budget_ns,
                        e.count,
                        e.misses,
                        e.unanswered + e.pending.size()};
      er.p50_ns = e.latency.Quantile(0.5);
      er.p99_ns = e.latency.Quantile(0.99);
      er.max_ns = e.latency.max();
      r.end_to_end.push_back(er);
    }
    r.health_events = health_events_;
    r.stop_reason = stop_reason_;
    return r;
  }

  const GraphSpec& spec_;
  ExecutorOptions opt_;
  Clock* clock_ = nullptr;
  bool threaded_ = false;
  std::string process_;
  int64_t duration_ns_ = 0;
  std::vector<std::unique_ptr<NodeState>> nodes_;  // topological order
  std::vector<TopicState> topics_;
  std::vector<EndToEndState> e2e_;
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

thread_local std::vector<NodeState*>* ExecutorImpl::t_deferred = nullptr;

// ---- Context ---------------------------------------------------------------------------------

int64_t Context::NowNs() const { return now_ns_; }
const std::string& Context::name() const { return node_->spec->name; }
const Params& Context::params() const { return node_->spec->params; }

bool Context::IsInput(std::string_view port) const {
  // input_index_ counts the wired inputs (the profile's order); optional ones may be missing.
  return input_index_ >= 0 && node_->spec->inputs[input_index_].port == port;
}
int Context::OutputIndex(std::string_view port) const {
  int i = node_->contract->OutputIndex(port);
  if (i < 0) {
    std::fprintf(stderr, "deixis: operator '%s' emits on undeclared output '%.*s'\n",
                 node_->spec->name.c_str(), static_cast<int>(port.size()), port.data());
    std::abort();  // a programming error in the operator, not bad input
  }
  return i;
}
flatbuffers::Offset<msg::Header> Context::MakeHeaderFor(int output, int64_t stamp_ns,
                                                        const MessagePtr& cause, int cause_input) {
  return exec_->MakeHeader(node_, output, stamp_ns, cause, cause_input);
}
flatbuffers::FlatBufferBuilder& Context::BuilderFor(int output) {
  if (builders_.empty()) {
    builders_.resize(node_->out_topics.size());
    allocators_.resize(node_->out_topics.size());
  }
  std::unique_ptr<flatbuffers::FlatBufferBuilder>& b = builders_[output];
  if (b == nullptr) {
    const TopicState& t = exec_->topics_[node_->out_topics[output]];
    if (t.writer != nullptr && t.writer->zero_copy()) {  // built in loaned shared memory
      auto loan = std::make_unique<LoanAllocator>(t.writer);
      const size_t capacity =
          dds::kSizeClasses[dds::SizeClassFor(dds::MaxMessageBytes(t.spec->type))];
      b = std::make_unique<flatbuffers::FlatBufferBuilder>(capacity, loan.get(), false);
      allocators_[output] = std::move(loan);
    } else {
      b = std::make_unique<flatbuffers::FlatBufferBuilder>(1024);
    }
  }
  return *b;
}
void Context::ClearBuilders() {
  for (auto& b : builders_)
    if (b != nullptr && b->GetSize() > 0) b->Clear();
}
void Context::EmitBuffer(int output, std::string_view type) {
  exec_->EmitBuilt(node_, output, type);
}
void Context::EmitMessage(int output, MessagePtr message) {
  exec_->Publish(node_->out_topics[output], std::move(message));
}
void Context::ScheduleAt(int64_t t_ns) { exec_->ScheduleAt(node_, t_ns); }
void Context::Report(msg::Severity severity, std::string what) {
  exec_->PublishHealth(severity, node_->spec->name, what);
}

// ---- Executor --------------------------------------------------------------------------------

Executor::Executor(std::unique_ptr<ExecutorImpl> impl) : impl_(std::move(impl)) {}
Executor::~Executor() = default;

Status Executor::Create(const GraphSpec& spec, const Registry& registry, ExecutorOptions options,
                        std::unique_ptr<Executor>* out) {
  auto impl = std::make_unique<ExecutorImpl>(spec, std::move(options));
  DEIXIS_RETURN_IF_ERROR(impl->Init(registry));
  out->reset(new Executor(std::move(impl)));
  return OkStatus();
}

Status Executor::Tap(std::string_view topic, std::function<void(const MessagePtr&)> fn) {
  return impl_->Tap(topic, std::move(fn));
}
Status Executor::Run() { return impl_->Run(); }
Status Executor::LogInvocations(std::function<void(const OperatorSpec&, std::vector<uint8_t>)> sink,
                                size_t batch_bytes) {
  return impl_->LogInvocations(std::move(sink), batch_bytes);
}
Status Executor::Drive(const DriveSpec& spec) { return impl_->Drive(spec); }
void Executor::RequestStop() { impl_->RequestStop(); }
RunReport Executor::Report() const { return impl_->Report(); }

}  // namespace deixis::graph
