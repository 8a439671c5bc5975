#include "graph/replay.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <set>

#include "graph/capture.h"
#include "graph/executor.h"
#include "graph/invocation_log.h"
#include "graph/mcap.h"
#include "messages/messages.h"
#include "messages/schemas.h"

namespace deixis::graph {

namespace {

// Stands in for a source operator: publishes its captured messages, as they were, at their
// capture times.
class CapturedSource final : public Operator {
 public:
  struct Item {
    int64_t at;
    int output;
    MessagePtr msg;
  };
  explicit CapturedSource(std::vector<Item> items) : items_(std::move(items)) {
    std::stable_sort(items_.begin(), items_.end(),
                     [](const Item& a, const Item& b) { return a.at < b.at; });
  }
  Status Open(Context& ctx) override {
    if (!items_.empty()) ctx.ScheduleAt(items_.front().at);
    return OkStatus();
  }
  Status OnTimer(Context& ctx) override {
    const int64_t now = ctx.NowNs();
    while (next_ < items_.size() && items_[next_].at <= now) {
      ctx.EmitMessage(items_[next_].output, items_[next_].msg);
      ++next_;
    }
    if (next_ >= items_.size()) return EndOfStream();
    ctx.ScheduleAt(items_[next_].at);
    return OkStatus();
  }

 private:
  std::vector<Item> items_;
  size_t next_ = 0;
};

bool IsSourceSpec(const OperatorSpec& op) {
  for (const auto& in : op.inputs)
    if (!in.back_edge) return false;
  return true;
}

// The captured messages of one topic, verified once when first read.
struct CapturedTopic {
  std::string type;
  std::vector<const mcap::Message*> raw;
  std::vector<MessagePtr> parsed;
};

struct Capture {
  std::unique_ptr<mcap::Reader> reader;
  int64_t start_ns = 0;
  std::map<std::string, CapturedTopic> topics;
  const mcap::Message* base = nullptr;
  uint64_t Order(const mcap::Message* m) const { return static_cast<uint64_t>(m - base); }
};

Status ReadCapture(const std::string& path, ReplayResult* result, Capture* cap) {
  DEIXIS_RETURN_IF_ERROR(mcap::Reader::Open(path, &cap->reader));
  const mcap::Reader& reader = *cap->reader;
  if (reader.truncated())
    return DataLoss(fmt::format("{}: the capture is incomplete ({}): replay needs a whole capture",
                                path, reader.note()));
  result->capture_clock = "virtual";
  for (const auto& c : reader.channels()) {
    if (auto it = c.metadata.find("clock"); it != c.metadata.end())
      result->capture_clock = it->second;
    if (auto it = c.metadata.find("mode"); it != c.metadata.end())
      result->capture_mode = it->second;
    if (auto it = c.metadata.find("start_ns"); it != c.metadata.end()) {
      const std::string& v = it->second;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), cap->start_ns);
      if (ec != std::errc() || end != v.data() + v.size() || cap->start_ns < 0)
        return DataLoss(fmt::format("{}: channel '{}' has start_ns '{}', not a time in nanoseconds",
                                    path, c.topic, v));
    }
  }
  std::map<uint16_t, const mcap::Channel*> by_id;
  for (const auto& c : reader.channels()) by_id[c.id] = &c;
  for (const auto& m : reader.messages()) {
    auto it = by_id.find(m.channel_id);
    if (it == by_id.end())
      return DataLoss(fmt::format("{}: a message on channel {}, which the capture never declares",
                                  path, m.channel_id));
    if (it->second->message_encoding == kInvocationEncoding) continue;
    CapturedTopic& t = cap->topics[it->second->topic];
    if (t.raw.empty()) {
      auto ty = it->second->metadata.find("type");
      t.type = ty == it->second->metadata.end() ? "" : ty->second;
    }
    t.raw.push_back(&m);
  }
  if (!reader.messages().empty()) {
    cap->base = &reader.messages()[0];
    result->capture_s =
        (reader.messages().back().log_time - reader.messages().front().log_time) / 1e9;
  }
  return OkStatus();
}

// Message `i` of a captured topic, verified as `type` (the profile's), or nullptr when the capture
// has no such message.
Status CapturedMessage(const std::string& path, const std::string& topic, const std::string& type,
                       CapturedTopic* t, size_t i, MessagePtr* out) {
  *out = nullptr;
  if (i >= t->raw.size()) return OkStatus();
  if (t->parsed.size() < t->raw.size()) t->parsed.resize(t->raw.size());
  if (t->parsed[i] == nullptr) {
    Status st = MessageFromBytes(type, t->raw[i]->data, &t->parsed[i]);
    if (!st.ok())
      return DataLoss(fmt::format("{}: topic '{}' message {}: {}", path, topic, t->raw[i]->sequence,
                                  st.message()));
  }
  *out = t->parsed[i];
  return OkStatus();
}

double Seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string DescribeInvocation(const GraphSpec& spec, const OperatorSpec& op, size_t entry,
                               const Invocation& inv, int64_t start_ns) {
  const double t = (inv.now_ns - start_ns) / 1e9;
  if (inv.kind != InvocationKind::kInput)
    return fmt::format("#{} ({}, at {:.6f} s)", entry, InvocationKindName(inv.kind), t);
  const InputSpec& in = op.inputs[static_cast<size_t>(inv.port)];
  return fmt::format("#{} (input {}: message #{} of topic {}, at {:.6f} s)", entry, in.port,
                     inv.index, in.topic, t);
}

Status ExactReplay(const std::string& path, const GraphSpec& profile, const Registry& registry,
                   Capture& cap, ReplayResult* result) {
  const mcap::Reader& reader = *cap.reader;
  // The invocation logs, by operator.
  std::map<std::string, const mcap::Channel*> log_channel;
  std::string process;
  bool process_known = false;
  uint64_t seed = profile.executor.seed;
  for (const auto& c : reader.channels()) {
    if (c.message_encoding != kInvocationEncoding) continue;
    auto op = c.metadata.find("operator");
    if (op == c.metadata.end())
      return DataLoss(
          fmt::format("{}: invocation log channel '{}' names no operator", path, c.topic));
    log_channel[op->second] = &c;
    if (auto p = c.metadata.find("process"); p != c.metadata.end()) {
      if (process_known && p->second != process)
        return DataLoss(fmt::format(
            "{}: invocation logs of two processes ('{}', '{}'): a capture holds one process", path,
            process, p->second));
      process = p->second;
      process_known = true;
    }
    if (auto sd = c.metadata.find("seed"); sd != c.metadata.end()) {
      const auto [end, ec] =
          std::from_chars(sd->second.data(), sd->second.data() + sd->second.size(), seed);
      if (ec != std::errc() || end != sd->second.data() + sd->second.size())
        return DataLoss(fmt::format("{}: invocation log '{}' has seed '{}', not a number", path,
                                    c.topic, sd->second));
    }
  }
  if (log_channel.empty())
    return FailedPrecondition(
        fmt::format("{} has no invocation logs (a capture made before deixis recorded what each "
                    "operator saw, or with `record: "
                    "{{invocations: false}}`): exact replay is impossible; `deixis replay "
                    "--system` re-drives its sources and compares "
                    "what the graph decides",
                    path));
  result->process = process;
  // The capture's seed: each operator's ctx.rng() draws what it drew.
  GraphSpec spec = profile;
  spec.executor.seed = seed;

  DriveSpec drive;
  std::map<const mcap::Channel*, std::vector<const mcap::Message*>> batches;
  for (const auto& m : reader.messages())
    for (const auto& [name, c] : log_channel)
      if (m.channel_id == c->id) batches[c].push_back(&m);
  std::map<std::string, const OperatorSpec*> op_of;
  std::set<std::string> source_topics, driven_topics;
  for (const auto& op : spec.operators) {
    if (op.process != process) continue;
    op_of[op.name] = &op;
    if (IsSourceSpec(op)) {
      for (const auto& o : op.outputs) source_topics.insert(o.topic);
      continue;
    }
    auto it = log_channel.find(op.name);
    if (it == log_channel.end())
      return FailedPrecondition(fmt::format(
          "{}: no invocation log for operator '{}' of process '{}': the capture was made "
          "with another profile (replay with that one)",
          path, op.name, process.empty() ? "(the only one)" : process));
    auto& b = batches[it->second];
    std::stable_sort(b.begin(), b.end(), [](const mcap::Message* x, const mcap::Message* y) {
      return x->sequence < y->sequence;
    });
    std::vector<Invocation>& log = drive.logs[op.name];
    for (size_t k = 0; k < b.size(); ++k) {
      if (b[k]->sequence != k)
        return DataLoss(
            fmt::format("{}: the invocation log of '{}' lacks batch {} (it has {} batches)", path,
                        op.name, k, b.size()));
      result->log_bytes += b[k]->data.size();
      Status st = DecodeInvocations(b[k]->data.data(), b[k]->data.size(), op.inputs.size(), &log);
      if (!st.ok())
        return DataLoss(
            fmt::format("{}: operator '{}', batch {}: {}", path, op.name, k, st.message()));
    }
    result->invocations += log.size();
    ++result->operators;
    for (const auto& o : op.outputs) driven_topics.insert(o.topic);
  }
  for (const auto& [name, c] : log_channel)
    if (!op_of.count(name))
      return FailedPrecondition(
          fmt::format("{}: an invocation log for operator '{}', which {} does not place in process "
                      "'{}': replay with the profile the capture was made with",
                      path, name, spec.file, process));
  if (result->operators == 0)
    return FailedPrecondition(
        fmt::format("{}: process '{}' of {} has no operator but sources: nothing to replay", path,
                    process, spec.file));
  for (const auto& t : spec.topics)
    if (driven_topics.count(t.name) && !cap.topics.count(t.name) &&
        reader.FindChannel(t.name) == nullptr)
      result->missing_topics.push_back(t.name);
  if (!result->missing_topics.empty())
    return FailedPrecondition(
        fmt::format("{}: no channel for {} of the topics this profile produces ({}): nothing could "
                    "be compared there; record "
                    "them (all topics: no `record: topics`), or replay with the profile the "
                    "capture was made with",
                    path, result->missing_topics.size(), fmt::join(result->missing_topics, ", ")));

  // Inputs: every captured message a driven operator reads, by topic index.
  Status lookup_error = OkStatus();
  std::set<std::pair<int, uint64_t>> read;
  drive.message = [&](int topic, uint64_t index) -> MessagePtr {
    const TopicSpec& t = spec.topics[static_cast<size_t>(topic)];
    auto it = cap.topics.find(t.name);
    if (it == cap.topics.end()) return nullptr;
    MessagePtr m;
    Status st = CapturedMessage(path, t.name, t.type, &it->second, index, &m);
    if (!st.ok()) {
      if (lookup_error.ok()) lookup_error = st;
      return nullptr;
    }
    if (read.insert({topic, index}).second) ++result->inputs;
    return m;
  };
  std::string current_op;
  size_t current_entry = 0;
  double opened_at = 0;
  drive.before = [&](const OperatorSpec& op, size_t entry) {
    current_op = op.name;
    current_entry = entry;
    if (entry > 0 && opened_at == 0) opened_at = Seconds();
  };

  VirtualClock clock(cap.start_ns);
  ExecutorOptions opt;
  opt.mode = ExecutorOptions::Mode::kSingle;
  opt.clock = &clock;
  opt.quiet = true;
  opt.isolated = true;
  opt.process = process;
  std::unique_ptr<Executor> exec;
  DEIXIS_RETURN_IF_ERROR(Executor::Create(spec, registry, opt, &exec));
  struct Produced {
    MessagePtr msg;
    std::string op;
    size_t entry;
  };
  std::map<std::string, std::vector<Produced>> produced;
  for (const auto& t : spec.topics) {
    if (!driven_topics.count(t.name)) continue;
    DEIXIS_RETURN_IF_ERROR(exec->Tap(
        t.name, [&produced, &current_op, &current_entry, name = t.name](const MessagePtr& m) {
          produced[name].push_back({m, current_op, current_entry});
        }));
  }
  const double t0 = Seconds();
  Status run = exec->Drive(drive);
  result->wall_s = Seconds() - t0;
  result->open_s = opened_at > 0 ? opened_at - t0 : result->wall_s;
  if (!lookup_error.ok()) return lookup_error;
  if (!run.ok()) return Status(run.code(), fmt::format("{}: {}", path, run.message()));

  // Byte for byte; a difference is then named field by field (header.trace masked, no tolerance).
  CompareOptions co;
  co.time_tolerance_ns = 0;
  uint64_t first_at = UINT64_MAX;
  auto consider = [&](uint64_t at, ReplayDifference d) {
    if (at < first_at) {
      first_at = at;
      result->first = std::move(d);
    }
  };
  auto describe = [&](const Produced& p) {
    const auto& log = drive.logs[p.op];
    return p.entry < log.size()
               ? DescribeInvocation(spec, *op_of[p.op], p.entry, log[p.entry], cap.start_ns)
               : "";
  };
  for (const auto& t : spec.topics) {
    if (!driven_topics.count(t.name)) continue;
    CapturedTopic& want = cap.topics[t.name];
    const auto& got = produced[t.name];
    const std::string producer =
        t.producer >= 0 ? spec.operators[static_cast<size_t>(t.producer)].name : "";
    const uint8_t* bfbs = nullptr;
    size_t size = 0;
    msg::BinarySchema(t.type, &bfbs, &size);
    const size_t n = std::min(want.raw.size(), got.size());
    for (size_t i = 0; i < n; ++i) {
      ++result->compared;
      ++result->per_topic[t.name];
      const auto& w = want.raw[i]->data;
      const MessageBuffer& g = *got[i].msg;
      if (w.size() == g.size() && std::equal(w.begin(), w.end(), g.data())) continue;
      MessagePtr wm;
      DEIXIS_RETURN_IF_ERROR(CapturedMessage(path, t.name, t.type, &want, i, &wm));
      if (auto d = CompareMessages(bfbs, wm->data(), g.data(), co)) {
        consider(cap.Order(want.raw[i]), ReplayDifference{t.name, want.raw[i]->sequence, i, *d,
                                                          got[i].op, describe(got[i])});
        break;
      }
    }
    if (want.raw.size() != got.size()) {
      ReplayDifference d{
          t.name,   n < want.raw.size() ? want.raw[n]->sequence : 0,
          n,        {"message count", std::to_string(want.raw.size()), std::to_string(got.size())},
          producer, ""};
      if (n < got.size()) d.invocation = describe(got[n]);
      consider(n < want.raw.size() ? cap.Order(want.raw[n])
                                   : (want.raw.empty() ? 0 : cap.Order(want.raw.back()) + 1),
               std::move(d));
    }
  }
  if (result->compared == 0 && !result->first)
    return FailedPrecondition(
        fmt::format("{}: no output message was compared (the operators produced nothing that the "
                    "capture holds, and the capture nothing they produced): this replay proves "
                    "nothing",
                    path));
  return OkStatus();
}

Status SystemReplay(const std::string& capture, const GraphSpec& spec, const Registry& registry,
                    const ReplayOptions& options, Capture& cap, ReplayResult* result) {
  const mcap::Reader& reader = *cap.reader;
  std::set<std::string> processes;
  for (const auto& op : spec.operators) processes.insert(op.process);
  if (processes.size() > 1)
    return FailedPrecondition(
        fmt::format("{}: a system replay schedules a whole graph in one process, and {} has {}: "
                    "replay its capture exactly (without --system)",
                    capture, spec.file, processes.size()));
  result->tolerance_ns = options.time_tolerance_ns >= 0       ? options.time_tolerance_ns
                         : result->capture_clock == "virtual" ? 0
                                                              : -1;
  // The source operators are replaced by their captured outputs.
  std::set<std::string> source_topics;
  std::map<std::string, std::vector<CapturedSource::Item>> feeds;
  for (const auto& op : spec.operators) {
    if (!IsSourceSpec(op)) continue;
    for (size_t k = 0; k < op.outputs.size(); ++k) {
      const std::string& topic = op.outputs[k].topic;
      if (reader.FindChannel(topic) == nullptr)
        return InvalidArgument(
            fmt::format("{}: no channel '{}', an output of the source '{}': the capture cannot "
                        "drive this graph",
                        capture, topic, op.name));
      source_topics.insert(topic);
      result->input_topics.push_back(topic);
      const std::string& type = spec.topics[spec.TopicIndex(topic)].type;
      for (const mcap::Message* m : cap.topics[topic].raw) {
        MessagePtr msg;
        Status st = MessageFromBytes(type, m->data, &msg);
        if (!st.ok())
          return DataLoss(fmt::format("{}: topic '{}' message {}: {}", capture, topic, m->sequence,
                                      st.message()));
        feeds[op.name].push_back(
            {static_cast<int64_t>(m->log_time), static_cast<int>(k), std::move(msg)});
        ++result->inputs;
      }
    }
  }
  if (feeds.empty() && result->input_topics.empty())
    return InvalidArgument(fmt::format("{} has no source operator to replay", spec.file));

  VirtualClock clock(cap.start_ns);
  ExecutorOptions opt;
  opt.mode = ExecutorOptions::Mode::kSingle;
  opt.clock = &clock;
  opt.quiet = true;
  // The replay ends where the capture ends (a run stopped by --duration or a signal stops there
  // too): 1 µs past its last message.
  if (!reader.messages().empty())
    opt.duration_s =
        (static_cast<int64_t>(reader.messages().back().log_time) - cap.start_ns + 1000) / 1e9;
  opt.make_operator = [&](const OperatorSpec& op) -> std::unique_ptr<Operator> {
    if (!IsSourceSpec(op)) return nullptr;
    return std::make_unique<CapturedSource>(std::move(feeds[op.name]));
  };
  std::unique_ptr<Executor> exec;
  DEIXIS_RETURN_IF_ERROR(Executor::Create(spec, registry, opt, &exec));
  // What the graph produces now, on every captured topic that is not an input (the runtime's own
  // health topics carry wall-clock budgets: not compared).
  std::map<std::string, std::vector<MessagePtr>> produced;
  for (const auto& t : spec.topics)
    if (!source_topics.count(t.name) && t.producer >= 0 && reader.FindChannel(t.name) == nullptr)
      result->missing_topics.push_back(t.name);
  // A replay that compares nothing, or not a topic the graph produces, proves nothing: it is an
  // error that names what the capture lacks (a capture made with `record: {topics: ...}`, or by
  // another profile), never "identical".
  if (!result->missing_topics.empty() && !options.update)
    return FailedPrecondition(fmt::format(
        "{}: no channel for {} of the topics this profile produces ({}): nothing could be compared "
        "there; record "
        "them (all topics: no `record: topics`), or replay with the profile the capture was made "
        "with",
        capture, result->missing_topics.size(), fmt::join(result->missing_topics, ", ")));
  for (const auto& t : spec.topics) {
    if (source_topics.count(t.name) || t.producer < 0 || reader.FindChannel(t.name) == nullptr)
      continue;
    DEIXIS_RETURN_IF_ERROR(exec->Tap(
        t.name, [&produced, name = t.name](const MessagePtr& m) { produced[name].push_back(m); }));
  }
  std::unique_ptr<Recorder> rewrite;
  const std::string tmp = capture + ".update";
  if (options.update)
    DEIXIS_RETURN_IF_ERROR(Recorder::Start(*exec, spec, &clock, true, {}, tmp, &rewrite));
  const double t0 = Seconds();
  DEIXIS_RETURN_IF_ERROR(exec->Run());
  result->wall_s = Seconds() - t0;
  if (rewrite) {
    DEIXIS_RETURN_IF_ERROR(rewrite->Finish());
    std::error_code ec;
    std::filesystem::rename(tmp, capture, ec);
    if (ec) return Internal(fmt::format("cannot replace {}: {}", capture, ec.message()));
  }

  CompareOptions co;
  co.time_tolerance_ns = std::max<int64_t>(result->tolerance_ns, 0);
  co.measure_times = result->tolerance_ns < 0;
  // The first difference is the earliest in the capture (time, then the order of publication),
  // whatever the topic: the cause comes before its effects.
  auto order = [&](const mcap::Message* m) { return cap.Order(m); };
  uint64_t first_at = UINT64_MAX;
  auto consider = [&](uint64_t at, ReplayDifference d) {
    if (at < first_at) {
      first_at = at;
      result->first = std::move(d);
    }
  };
  // Topics in the graph's (sorted) order; within a topic, message by message.
  for (const auto& t : spec.topics) {
    if (source_topics.count(t.name) || t.producer < 0 || reader.FindChannel(t.name) == nullptr)
      continue;
    const auto& want = cap.topics[t.name].raw;
    const auto& got = produced[t.name];
    const uint8_t* bfbs = nullptr;
    size_t size = 0;
    msg::BinarySchema(t.type, &bfbs, &size);
    const size_t n = std::min(want.size(), got.size());
    for (size_t i = 0; i < n; ++i) {
      ++result->compared;
      ++result->per_topic[t.name];
      MessagePtr w;
      Status st = MessageFromBytes(t.type, want[i]->data, &w);
      if (!st.ok())
        return DataLoss(fmt::format("{}: topic '{}' message {}: {}", capture, t.name,
                                    want[i]->sequence, st.message()));
      if (w->size() == got[i]->size() &&
          std::equal(w->data(), w->data() + w->size(), got[i]->data()))
        continue;
      int64_t shift = 0;
      co.max_time_shift_ns = &shift;
      if (auto d = CompareMessages(bfbs, w->data(), got[i]->data(), co)) {
        consider(order(want[i]), ReplayDifference{t.name, want[i]->sequence, i, *d, "", ""});
        break;
      }
      if (shift > 0) {
        ++result->time_shifted;
        result->max_time_shift_ns = std::max(result->max_time_shift_ns, shift);
      }
    }
    if (want.size() != got.size())
      consider(n < want.size() ? order(want[n]) : (want.empty() ? 0 : order(want.back()) + 1),
               ReplayDifference{
                   t.name,
                   n < want.size() ? want[n]->sequence : 0,
                   n,
                   {"message count", std::to_string(want.size()), std::to_string(got.size())},
                   "",
                   ""});
  }
  if (result->compared == 0 && !result->first && !options.update)
    return FailedPrecondition(
        fmt::format("{}: no output message was compared (the graph produced nothing that the "
                    "capture holds, and the capture nothing it produced): this replay proves "
                    "nothing",
                    capture));
  return OkStatus();
}

}  // namespace

Status Replay(const std::string& capture, const GraphSpec& spec, const Registry& registry,
              const ReplayOptions& options, ReplayResult* result) {
  *result = ReplayResult{};
  Capture cap;
  DEIXIS_RETURN_IF_ERROR(ReadCapture(capture, result, &cap));
  if (options.update && options.mode != ReplayMode::kSystem)
    return InvalidArgument(
        "--update rewrites a capture with what a system replay produces: it needs --system");
  if (options.mode == ReplayMode::kSystem) {
    result->mode = "system";
    return SystemReplay(capture, spec, registry, options, cap, result);
  }
  result->mode = "exact";
  return ExactReplay(capture, spec, registry, cap, result);
}

}  // namespace deixis::graph
