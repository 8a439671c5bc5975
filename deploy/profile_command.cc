#include "deploy/profile_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "deploy/cli_support.h"
#include "graph/executor.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "messages/messages.h"

namespace deixis::cli {

namespace {

namespace fs = std::filesystem;

struct Samples {
  std::vector<int64_t> v;  // ns
  int64_t Q(double q) const {
    if (v.empty()) return 0;
    std::vector<int64_t> s = v;
    const size_t k =
        std::min(s.size() - 1, static_cast<size_t>(std::ceil(q * s.size())) - (q > 0 ? 1 : 0));
    std::nth_element(s.begin(), s.begin() + static_cast<long>(k), s.end());
    return s[k];
  }
  int64_t Max() const { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }
  nlohmann::json Json() const {
    return {{"count", v.size()},
            {"p50_us", Q(0.5) / 1e3},
            {"p90_us", Q(0.9) / 1e3},
            {"p99_us", Q(0.99) / 1e3},
            {"max_us", Max() / 1e3}};
  }
};

struct Span {  // one operator invocation that emitted a message, for the trace and timeline
  int node;
  int64_t begin, end;
  std::string topic;
  uint64_t seq;
};

// A histogram of `s` (µs, log-spaced bins) as an SVG.
std::string HistogramSvg(const Samples& s, const std::string& title) {
  const int W = 360, H = 120, bins = 30;
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}'><text x='4' y='12' "
      "font-size='11'>{} (n={})</text>",
      W, H + 30, title, s.v.size());
  if (s.v.empty()) return svg + "</svg>";
  double lo = 1e300, hi = 0;
  for (int64_t x : s.v) {
    const double us = std::max(0.01, x / 1e3);
    lo = std::min(lo, us);
    hi = std::max(hi, us);
  }
  lo = std::log10(lo);
  hi = std::max(std::log10(hi), lo + 1e-3);
  std::vector<int> c(bins, 0);
  for (int64_t x : s.v) {
    const double l = std::log10(std::max(0.01, x / 1e3));
    ++c[std::min(bins - 1, static_cast<int>((l - lo) / (hi - lo) * bins))];
  }
  const int top = *std::max_element(c.begin(), c.end());
  for (int i = 0; i < bins; ++i) {
    const double h = top ? static_cast<double>(c[i]) / top * H : 0;
    svg += fmt::format("<rect x='{:.1f}' y='{:.1f}' width='{:.1f}' height='{:.1f}' fill='#4a7'/>",
                       4 + i * (W - 8.0) / bins, 16 + H - h, (W - 8.0) / bins - 1, h);
  }
  svg += fmt::format(
      "<text x='4' y='{}' font-size='10'>{:.3g} µs</text><text x='{}' y='{}' font-size='10' "
      "text-anchor='end'>{:.3g} µs (log scale)</text></svg>",
      H + 28, std::pow(10, lo), W - 4, H + 28, std::pow(10, hi));
  return svg;
}

std::string Html(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

}  // namespace

int Profile(const ProfileOptions& o) {
  graph::GraphSpec spec;
  if (!LoadProfile(o.profile, &spec)) return 1;
  if (!spec.executor.trace) {
    std::fprintf(stderr,
                 "deixis profile: %s has `executor: {trace: false}`: profiling reads the headers' "
                 "trace stamps\n",
                 o.profile.c_str());
    return 1;
  }
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "deixis profile: cannot make %s: %s\n", o.out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }
  RunClocks clocks;
  graph::ExecutorOptions opt = RunOptions(spec, /*fast=*/false, &clocks);
  opt.process = o.process;
  opt.duration_s = o.duration_s;
  opt.quiet = true;
  std::unique_ptr<graph::Executor> exec;
  if (auto st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec); !st.ok()) {
    std::fprintf(stderr, "deixis profile: %s\n", st.message().c_str());
    return 1;
  }
  // What each published message says of its own making: its last hop (who made it from what,
  // when it was handed over and when it was emitted), the hop before (when its cause was
  // emitted), and its origin.
  std::mutex mu;
  std::map<int, Samples> op_latency;  // node -> emitted - received
  std::map<std::pair<int, int>, Samples>
      edge_latency;                    // (input topic, node) -> received - cause emitted
  std::map<int, Samples> from_origin;  // topic -> publication - origin
  std::vector<Span> spans;
  struct Gesture {
    int64_t end_ns, seen_ns;
    std::string kind;
  };
  std::vector<Gesture> gestures;
  std::vector<std::pair<int64_t, uint32_t>> commands;  // publication, id
  std::map<uint32_t, int64_t> started;                 // command id -> the robot started it
  const int64_t t0 = clocks.steady.NowNs();
  for (size_t ti = 0; ti < spec.topics.size(); ++ti) {
    const auto& t = spec.topics[ti];
    (void)exec->Tap(t.name, [&, ti, type = t.type](const graph::MessagePtr& m) {
      const int64_t now = clocks.steady.NowNs();
      const msg::Header* h = msg::HeaderOf(m->data());
      std::lock_guard<std::mutex> lk(mu);
      if (h != nullptr && h->trace() != nullptr && h->trace()->size() > 0) {
        const auto n = h->trace()->size();
        const msg::TraceHop* last = h->trace()->Get(n - 1);
        op_latency[last->node()].v.push_back(last->emitted_ns() - last->received_ns());
        spans.push_back({last->node(), last->received_ns(), last->emitted_ns(),
                         spec.topics[ti].name, h->seq()});
        if (n >= 2 && last->topic() < spec.topics.size())
          edge_latency[{last->topic(), last->node()}].v.push_back(
              last->received_ns() - h->trace()->Get(n - 2)->emitted_ns());
      }
      if (h != nullptr && spec.topics[ti].producer >= 0)
        from_origin[static_cast<int>(ti)].v.push_back(now - h->origin_ns());
      if (type == "GestureEvent") {
        if (const auto* g = m->As<msg::GestureEvent>())
          gestures.push_back({g->end_ns(), now, msg::EnumNameGestureKind(g->gesture())});
      } else if (type == "RobotCommand") {
        if (const auto* c = m->As<msg::RobotCommand>()) commands.push_back({now, c->id()});
      } else if (type == "RobotStatus") {
        const auto* s = m->As<msg::RobotStatus>();
        if (s != nullptr && s->state() == msg::RobotState::Progress && s->progress() == 0.0f)
          started.emplace(s->command_id(), s->header()->stamp_ns());
      }
    });
  }
  StopOnSignal stop(exec.get());
  std::printf("profiling %s (live clock, %s executor)...\n", o.profile.c_str(),
              graph::ExecutorModeName(spec.executor.mode));
  std::fflush(stdout);
  Status st = exec->Run();
  if (!st.ok()) {
    std::fprintf(stderr, "deixis profile: %s\n", st.message().c_str());
    return 1;
  }
  const graph::RunReport r = exec->Report();
  std::lock_guard<std::mutex> lk(mu);

  // Gesture end -> the robot's first command and its start.
  Samples to_command, to_start;
  for (const auto& g : gestures) {
    for (const auto& [at, id] : commands) {
      if (at < g.seen_ns) continue;
      to_command.v.push_back(at - g.end_ns);
      if (auto it = started.find(id); it != started.end())
        to_start.v.push_back(it->second - g.end_ns);
      break;
    }
  }
  auto node_name = [&](int n) {
    return n >= 0 && n < static_cast<int>(spec.operators.size()) ? spec.operators[n].name : "?";
  };

  nlohmann::json j;
  j["profile"] = o.profile;
  j["mode"] = graph::ExecutorModeName(spec.executor.mode);
  j["wall_s"] = r.wall_time_s;
  j["operators"] = nlohmann::json::object();
  for (const auto& [n, s] : op_latency) j["operators"][node_name(n)] = s.Json();
  j["edges"] = nlohmann::json::array();
  for (const auto& [k, s] : edge_latency) {
    auto e = s.Json();
    e["topic"] = spec.topics[k.first].name;
    e["operator"] = node_name(k.second);
    j["edges"].push_back(e);
  }
  j["from_origin"] = nlohmann::json::object();
  for (const auto& [t, s] : from_origin) j["from_origin"][spec.topics[t].name] = s.Json();
  j["gesture_end_to_first_command"] = to_command.Json();
  j["gesture_end_to_robot_start"] = to_start.Json();
  j["deadline_misses"] = {{"period", r.period_misses},
                          {"budget", r.budget_misses},
                          {"end_to_end", r.end_to_end_misses}};
  // Every invocation (also those that emit nothing, like the DTW bank on most frames), as the
  // executor measured it.
  j["handling"] = nlohmann::json::object();
  for (const auto& op : r.operators)
    j["handling"][op.name] = {{"handled", op.handled},
                              {"timers", op.timers},
                              {"p50_us", op.p50_ns / 1e3},
                              {"p99_us", op.p99_ns / 1e3},
                              {"max_us", op.max_ns / 1e3}};

  // Chrome trace events: one track (thread) per operator, one slice per message it emitted.
  nlohmann::json events = nlohmann::json::array();
  for (size_t n = 0; n < spec.operators.size(); ++n)
    events.push_back({{"ph", "M"},
                      {"name", "thread_name"},
                      {"pid", 1},
                      {"tid", n},
                      {"args", {{"name", spec.operators[n].name}}}});
  events.push_back({{"ph", "M"},
                    {"name", "process_name"},
                    {"pid", 1},
                    {"tid", 0},
                    {"args", {{"name", spec.name}}}});
  for (const auto& s : spans)
    events.push_back({{"ph", "X"},
                      {"name", s.topic},
                      {"cat", node_name(s.node)},
                      {"pid", 1},
                      {"tid", s.node},
                      {"ts", (s.begin - t0) / 1e3},
                      {"dur", std::max<int64_t>(s.end - s.begin, 0) / 1e3},
                      {"args", {{"seq", s.seq}}}});
  nlohmann::json trace{{"traceEvents", events}, {"displayTimeUnit", "ms"}};
  std::ofstream(fs::path(o.out_dir) / "trace.json") << trace.dump() << "\n";
  std::ofstream(fs::path(o.out_dir) / "profile.json") << j.dump(2) << "\n";

  // The HTML report.
  std::string html =
      "<!doctype html><html><head><meta charset='utf-8'><title>deixis profile</title><style>"
      "body{font-family:sans-serif;margin:20px}table{border-collapse:collapse}td,th{padding:3px "
      "8px;"
      "border-bottom:1px solid #ccc;text-align:right}th:first-child,td:first-child{text-align:left}"
      "svg{margin:4px}</style></head><body>";
  html += fmt::format(
      "<h1>deixis profile: {}</h1><p>{} executor, live clock, {:.1f} s; deadline misses: period "
      "{}, budget {}, "
      "end-to-end {}. Open <code>trace.json</code> in Perfetto (ui.perfetto.dev) for every "
      "slice.</p>",
      Html(o.profile), graph::ExecutorModeName(spec.executor.mode), r.wall_time_s, r.period_misses,
      r.budget_misses, r.end_to_end_misses);
  auto table = [&](const std::string& title,
                   const std::vector<std::pair<std::string, const Samples*>>& rows) {
    html += "<h2>" + title +
            "</h2><table><tr><th></th><th>count</th><th>p50 µs</th><th>p90 µs</th><th>p99 "
            "µs</th><th>max µs</th></tr>";
    for (const auto& [name, s] : rows)
      html += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td></"
          "tr>",
          Html(name), s->v.size(), s->Q(0.5) / 1e3, s->Q(0.9) / 1e3, s->Q(0.99) / 1e3,
          s->Max() / 1e3);
    html += "</table>";
  };
  std::vector<std::pair<std::string, const Samples*>> rows;
  for (const auto& [n, s] : op_latency) rows.push_back({node_name(n), &s});
  table("Operators: input handed over to message emitted (from the trace stamps)", rows);
  html += "<div>";
  for (const auto& [n, s] : op_latency) html += HistogramSvg(s, node_name(n));
  html += "</div>";
  html +=
      "<h2>Every invocation (the executor's own "
      "measure)</h2><table><tr><th></th><th>handled</th><th>timers</th>"
      "<th>p50 µs</th><th>p99 µs</th><th>max µs</th></tr>";
  for (const auto& op : r.operators)
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.1f}</td><td>{:.1f}</td><td>{:.1f}</td></tr>",
        Html(op.name), op.handled, op.timers, op.p50_ns / 1e3, op.p99_ns / 1e3, op.max_ns / 1e3);
  html += "</table>";
  rows.clear();
  for (const auto& [k, s] : edge_latency)
    rows.push_back({spec.topics[k.first].name + " → " + node_name(k.second), &s});
  table("Edges (published to received)", rows);
  rows.clear();
  for (const auto& [t, s] : from_origin) rows.push_back({spec.topics[t].name, &s});
  table("End to end: sensor frame's origin to each topic", rows);
  table("A recognised gesture's end to the robot",
        {{"first command", &to_command}, {"robot starts it", &to_start}});
  // Timeline: the first 10 s of slices, one row per operator.
  const int row_h = 18, width = 1200;
  const double window_us = 10e6;
  html += fmt::format(
      "<h2>Timeline (first 10 s)</h2><svg xmlns='http://www.w3.org/2000/svg' width='{}' "
      "height='{}'>",
      width + 120, row_h * static_cast<int>(spec.operators.size()) + 20);
  for (size_t n = 0; n < spec.operators.size(); ++n)
    html += fmt::format("<text x='0' y='{}' font-size='11'>{}</text>", row_h * n + 13,
                        Html(spec.operators[n].name));
  for (const auto& s : spans) {
    const double b = (s.begin - t0) / 1e3, d = std::max(1.0, (s.end - s.begin) / 1e3);
    if (b > window_us) continue;
    html += fmt::format(
        "<rect x='{:.1f}' y='{}' width='{:.2f}' height='{}' fill='#c53'><title>{} seq {} {:.1f} "
        "µs</title></rect>",
        120 + b / window_us * width, row_h * s.node + 2, std::max(0.5, d / window_us * width),
        row_h - 4, Html(s.topic), s.seq, d);
  }
  html += "</svg></body></html>\n";
  std::ofstream(fs::path(o.out_dir) / "report.html") << html;

  std::printf("%-22s %8s %10s %10s %10s %10s\n", "operator", "count", "p50 us", "p90 us", "p99 us",
              "max us");
  for (const auto& [n, s] : op_latency)
    std::printf("%-22s %8zu %10.1f %10.1f %10.1f %10.1f\n", node_name(n).c_str(), s.v.size(),
                s.Q(0.5) / 1e3, s.Q(0.9) / 1e3, s.Q(0.99) / 1e3, s.Max() / 1e3);
  std::printf("%-22s %8s %10s %10s %10s %10s\n", "from origin to", "count", "p50 us", "p90 us",
              "p99 us", "max us");
  for (const auto& [t, s] : from_origin)
    std::printf("%-22s %8zu %10.1f %10.1f %10.1f %10.1f\n", spec.topics[t].name.c_str(), s.v.size(),
                s.Q(0.5) / 1e3, s.Q(0.9) / 1e3, s.Q(0.99) / 1e3, s.Max() / 1e3);
  std::printf(
      "gesture end -> first robot command: %zu, p50 %.1f ms, max %.1f ms; -> robot starts: p50 "
      "%.1f ms, max %.1f ms\n",
      to_command.v.size(), to_command.Q(0.5) / 1e6, to_command.Max() / 1e6, to_start.Q(0.5) / 1e6,
      to_start.Max() / 1e6);
  std::printf(
      "deadline misses: period %llu, budget %llu, end-to-end %llu\nwrote "
      "%s/{profile.json,trace.json,report.html}\n",
      static_cast<unsigned long long>(r.period_misses),
      static_cast<unsigned long long>(r.budget_misses),
      static_cast<unsigned long long>(r.end_to_end_misses), o.out_dir.c_str());
  return 0;
}

}  // namespace deixis::cli
