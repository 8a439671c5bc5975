#include "graph/executor_impl.h"

namespace deixis::graph {

Status ExecutorImpl::StartTransport() {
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
      DEIXIS_RETURN_IF_ERROR(participant_->CreateWriter(ts.name, dds::MaxMessageBytes(ts.type), &w,
                                                        qos, nullptr, true));
      topics_[t].net_writer = w.get();
      writers_.push_back(std::move(w));
    }
    topics_[t].transport = shm && other_host ? "dds shared memory + udp"
                           : shm             ? "dds shared memory"
                                             : "dds udp";
    topics_[t].qos = QosText(qos);
  }
  return OkStatus();
}

// The readers of topics from other processes (and from programs outside the graph), made once the
// operators are open and their threads run: a writer that waits for its readers (the tracker
// bridge does) starts only when deixis is ready, and nothing is handed to an operator before its
// Open or piles up in a queue nobody serves yet.
Status ExecutorImpl::StartReaders() {
  const std::string host = HostOf(process_);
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
        qos, !may_block, ProducerHost(ts) != host));
    topics_[t].transport =
        r->zero_copy() && ProducerHost(ts) == host ? "dds shared memory" : "dds udp";
    topics_[t].qos = QosText(qos);
    readers_.push_back(std::move(r));
  }
  return OkStatus();
}

void ExecutorImpl::Publish(int topic, MessagePtr msg) {
  TopicState& t = topics_[topic];
  for (dds::Writer* w : {t.writer, t.net_writer})
    if (w != nullptr)
      if (Status st = w->Write(msg->data(), msg->size()); !st.ok())
        PublishHealth(msg::Severity::Error, "transport", st.message());
  Deliver(topic, std::move(msg));
}

void ExecutorImpl::EmitBuilt(NodeState* n, int output, std::string_view type) {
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

void ExecutorImpl::Deliver(int topic, MessagePtr msg) {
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

void ExecutorImpl::Enqueue(NodeState* n, int port, const MessagePtr& msg, uint64_t arrival,
                           uint64_t index, int64_t now) {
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

flatbuffers::Offset<msg::Header> ExecutorImpl::MakeHeader(NodeState* n, int output,
                                                          int64_t stamp_ns, const MessagePtr& cause,
                                                          int cause_input) {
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
    if (cause != nullptr && cause_input >= 0 && cause_input < static_cast<int>(n->inputs.size())) {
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

}  // namespace deixis::graph
