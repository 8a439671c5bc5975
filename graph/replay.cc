#include "graph/replay.h"

#include <charconv>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

#include "graph/capture.h"
#include "graph/executor.h"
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
    std::stable_sort(items_.begin(), items_.end(), [](const Item& a, const Item& b) { return a.at < b.at; });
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

double Seconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

Status Replay(const std::string& capture, const GraphSpec& spec, const Registry& registry, const ReplayOptions& options,
              ReplayResult* result) {
  *result = ReplayResult{};
  std::unique_ptr<mcap::Reader> reader;
  DEIXIS_RETURN_IF_ERROR(mcap::Reader::Open(capture, &reader));
  if (reader->truncated())
    return DataLoss(fmt::format("{}: the capture is incomplete ({}): replay needs a whole capture", capture, reader->note()));
  // The capture's clock and start.
  int64_t start_ns = 0;
  result->capture_clock = "virtual";
  for (const auto& c : reader->channels()) {
    if (auto it = c.metadata.find("clock"); it != c.metadata.end()) result->capture_clock = it->second;
    if (auto it = c.metadata.find("start_ns"); it != c.metadata.end()) {
      const std::string& v = it->second;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), start_ns);
      if (ec != std::errc() || end != v.data() + v.size() || start_ns < 0)
        return DataLoss(fmt::format("{}: channel '{}' has start_ns '{}', not a time in nanoseconds", capture, c.topic, v));
    }
  }
  result->tolerance_ns = options.time_tolerance_ns >= 0 ? options.time_tolerance_ns
                         : result->capture_clock == "virtual" ? 0 : 5'000'000;
  // Captured messages by topic, in order.
  std::map<uint16_t, const mcap::Channel*> by_id;
  for (const auto& c : reader->channels()) by_id[c.id] = &c;
  std::map<std::string, std::vector<const mcap::Message*>> captured;
  for (const auto& m : reader->messages()) {
    auto it = by_id.find(m.channel_id);
    if (it == by_id.end()) return DataLoss(fmt::format("{}: a message on channel {}, which the capture never declares", capture, m.channel_id));
    captured[it->second->topic].push_back(&m);
  }
  if (!reader->messages().empty())
    result->capture_s = (reader->messages().back().log_time - reader->messages().front().log_time) / 1e9;

  // The source operators are replaced by their captured outputs.
  std::set<std::string> source_topics;
  std::map<std::string, std::vector<CapturedSource::Item>> feeds;
  for (const auto& op : spec.operators) {
    if (!IsSourceSpec(op)) continue;
    for (size_t k = 0; k < op.outputs.size(); ++k) {
      const std::string& topic = op.outputs[k].topic;
      if (reader->FindChannel(topic) == nullptr)
        return InvalidArgument(fmt::format("{}: no channel '{}', an output of the source '{}': the capture cannot drive this graph",
                                           capture, topic, op.name));
      source_topics.insert(topic);
      result->input_topics.push_back(topic);
      const std::string& type = spec.topics[spec.TopicIndex(topic)].type;
      for (const mcap::Message* m : captured[topic]) {
        MessagePtr msg;
        Status st = MessageFromBytes(type, m->data, &msg);
        if (!st.ok()) return DataLoss(fmt::format("{}: topic '{}' message {}: {}", capture, topic, m->sequence, st.message()));
        feeds[op.name].push_back({static_cast<int64_t>(m->log_time), static_cast<int>(k), std::move(msg)});
        ++result->inputs;
      }
    }
  }
  if (feeds.empty() && result->input_topics.empty()) return InvalidArgument(fmt::format("{} has no source operator to replay", spec.file));

  VirtualClock clock(start_ns);
  ExecutorOptions opt;
  opt.mode = ExecutorOptions::Mode::kSingle;
  opt.clock = &clock;
  opt.quiet = true;
  // The replay ends where the capture ends (a run stopped by --duration or a signal stops there
  // too): 1 µs past its last message.
  if (!reader->messages().empty())
    opt.duration_s = (static_cast<int64_t>(reader->messages().back().log_time) - start_ns + 1000) / 1e9;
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
    if (!source_topics.count(t.name) && t.producer >= 0 && reader->FindChannel(t.name) == nullptr)
      result->missing_topics.push_back(t.name);
  // A replay that compares nothing, or not a topic the graph produces, proves nothing: it is an
  // error that names what the capture lacks (a capture made with `record: {topics: ...}`, or by
  // another profile), never "identical".
  if (!result->missing_topics.empty() && !options.update)
    return FailedPrecondition(fmt::format(
        "{}: no channel for {} of the topics this profile produces ({}): nothing could be compared there; record "
        "them (all topics: no `record: topics`), or replay with the profile the capture was made with",
        capture, result->missing_topics.size(), fmt::join(result->missing_topics, ", ")));
  for (const auto& t : spec.topics) {
    if (source_topics.count(t.name) || t.producer < 0 || reader->FindChannel(t.name) == nullptr) continue;
    DEIXIS_RETURN_IF_ERROR(exec->Tap(t.name, [&produced, name = t.name](const MessagePtr& m) { produced[name].push_back(m); }));
  }
  std::unique_ptr<Recorder> rewrite;
  const std::string tmp = capture + ".update";
  if (options.update) DEIXIS_RETURN_IF_ERROR(Recorder::Start(*exec, spec, &clock, true, {}, tmp, &rewrite));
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
  co.time_tolerance_ns = result->tolerance_ns;
  // The first difference is the earliest in the capture (time, then the order of publication),
  // whatever the topic: the cause comes before its effects.
  const mcap::Message* base = reader->messages().empty() ? nullptr : &reader->messages()[0];
  auto order = [&](const mcap::Message* m) { return static_cast<uint64_t>(m - base); };
  uint64_t first_at = UINT64_MAX;
  auto consider = [&](uint64_t at, ReplayDifference d) {
    if (at < first_at) {
      first_at = at;
      result->first = std::move(d);
    }
  };
  // Topics in the graph's (sorted) order; within a topic, message by message.
  for (const auto& t : spec.topics) {
    if (source_topics.count(t.name) || t.producer < 0 || reader->FindChannel(t.name) == nullptr) continue;
    const auto& want = captured[t.name];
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
      if (!st.ok()) return DataLoss(fmt::format("{}: topic '{}' message {}: {}", capture, t.name, want[i]->sequence, st.message()));
      if (w->size() == got[i]->size() && std::equal(w->data(), w->data() + w->size(), got[i]->data())) continue;
      if (auto d = CompareMessages(bfbs, w->data(), got[i]->data(), co)) {
        consider(order(want[i]), ReplayDifference{t.name, want[i]->sequence, i, *d});
        break;
      }
    }
    if (want.size() != got.size())
      consider(n < want.size() ? order(want[n]) : (want.empty() ? 0 : order(want.back()) + 1),
               ReplayDifference{t.name, n < want.size() ? want[n]->sequence : 0, n,
                                {"message count", std::to_string(want.size()), std::to_string(got.size())}});
  }
  if (result->compared == 0 && !result->first && !options.update)
    return FailedPrecondition(fmt::format("{}: no output message was compared (the graph produced nothing that the "
                                          "capture holds, and the capture nothing it produced): this replay proves "
                                          "nothing",
                                          capture));
  return OkStatus();
}

}  // namespace deixis::graph
