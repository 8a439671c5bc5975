#include "graph/executor_impl.h"

namespace deixis::graph {

thread_local std::vector<NodeState*>* ExecutorImpl::t_deferred = nullptr;

void ExecutorImpl::RunSingle() {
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

NodeState* ExecutorImpl::NextReady() {
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it)
    if (BestInput(it->get()) >= 0) return it->get();
  return nullptr;
}

int ExecutorImpl::BestInput(NodeState* n) {
  int best = -1;
  for (size_t i = 0; i < n->inputs.size(); ++i) {
    const Ring& q = n->inputs[i]->q;
    if (!q.empty() && (best < 0 || q.front().arrival < n->inputs[best]->q.front().arrival))
      best = static_cast<int>(i);
  }
  return best;
}

bool ExecutorImpl::WaitUntil(int64_t t) {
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

void ExecutorImpl::RunThreaded() {
  for (auto& n : nodes_) {
    n->inline_ok = true;
    for (int topic : n->out_topics)
      for (auto& [sub, port] : topics_[topic].subs)
        if (sub->inputs[port]->spec->policy == QueuePolicy::kBlock) n->inline_ok = false;
  }
  for (auto& n : nodes_) n->thread = std::thread([this, p = n.get()] { Worker(p); });
  readers_status_ = StartReaders();
  for (;;) {
    if (!readers_status_.ok()) {
      stop_reason_ = fmt::format("error: {}", readers_status_.message());
      break;
    }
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

void ExecutorImpl::Worker(NodeState* n) {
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

void ExecutorImpl::InvokeFrom(NodeState* n, int port, std::unique_lock<std::mutex>& lk) {
  Delivery d = n->inputs[port]->q.Pop();
  lk.unlock();
  n->space_cv.notify_all();
  Invoke(n, port, std::move(d.msg), d.index, clock_->NowNs());
  work_.fetch_sub(1, std::memory_order_acq_rel);
}

void ExecutorImpl::RunDeferred(std::vector<NodeState*>* deferred) {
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

void ExecutorImpl::Invoke(NodeState* n, int port, MessagePtr msg, uint64_t index, int64_t now) {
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

void ExecutorImpl::InvokeTimer(NodeState* n, int64_t now) {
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

void ExecutorImpl::After(NodeState* n, const Status& st, int64_t steady_ns, int64_t clock_ns) {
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

void ExecutorImpl::ScheduleAt(NodeState* n, int64_t t) {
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

}  // namespace deixis::graph
