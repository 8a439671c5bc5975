#include "graph/executor_impl.h"

namespace deixis::graph {

Status ExecutorImpl::Init(const Registry& reg) {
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
      if ((ts.producer >= 0 && node_of[ts.producer] < 0) || ts.external()) {
        if (opt_.isolated) {
          // Driven by a capture: the topic's messages come from it, not from DDS.
        } else if (!threaded_)
          return FailedPrecondition(fmt::format(
              "input '{}.{}' reads topic '{}' from {}: a process fed by others needs the "
              "threaded executor (`executor: {{mode: threaded}}`, not --fast)",
              n->spec->name, in.port, in.topic,
              ts.external() ? std::string("a program outside deixis (`external:`)")
                            : "process '" + spec_.operators[ts.producer].process + "'"));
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

std::string ExecutorImpl::ProducerHost(const TopicSpec& t) const {
  return t.external() ? t.external_host : HostOf(spec_.operators[t.producer].process);
}

std::string ExecutorImpl::HostOf(const std::string& process) const {
  for (const auto& p : spec_.processes)
    if (p.name == process) return p.host;
  return "";
}

Status ExecutorImpl::Tap(std::string_view topic, std::function<void(const MessagePtr&)> fn) {
  int t = spec_.TopicIndex(topic);
  if (t < 0) return NotFound(fmt::format("no topic '{}'", topic));
  topics_[t].taps.push_back(std::move(fn));
  return OkStatus();
}

Status ExecutorImpl::Run() {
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
  if (!readers_status_.ok()) return readers_status_;
  return first;
}

Status ExecutorImpl::CallOpen(NodeState* n, int64_t now) {
  n->ctx.now_ns_ = now;
  Log(n, {InvocationKind::kOpen, -1, 0, now});
  return n->op->Open(n->ctx);
}

Status ExecutorImpl::CallClose(NodeState* n, int64_t now) {
  n->ctx.now_ns_ = now;
  Log(n, {InvocationKind::kClose, -1, 0, now});
  return n->op->Close(n->ctx);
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
