#include "graph/report.h"

#include <fmt/format.h>

namespace deixis::graph {
namespace {
double Us(int64_t ns) { return static_cast<double>(ns) / 1e3; }
double Ms(int64_t ns) { return static_cast<double>(ns) / 1e6; }
}  // namespace

nlohmann::json ReportToJson(const RunReport& r) {
  nlohmann::json j;
  j["profile"] = r.profile;
  j["process"] = r.process;
  j["mode"] = r.mode;
  j["clock"] = r.virtual_clock ? "virtual" : "steady";
  j["wall_time_s"] = r.wall_time_s;
  j["clock_time_s"] = r.clock_time_s;
  j["stop_reason"] = r.stop_reason;
  j["topics"] = nlohmann::json::object();
  for (const auto& t : r.topics) {
    j["topics"][t.name] = {
        {"type", t.type}, {"messages", t.messages}, {"drops", t.drops}, {"transport", t.transport}};
    if (!t.qos.empty()) j["topics"][t.name]["qos"] = t.qos;
  }
  j["operators"] = nlohmann::json::object();
  for (const auto& o : r.operators)
    j["operators"][o.name] = {{"type", o.type},         {"handled", o.handled},
                              {"timers", o.timers},     {"errors", o.errors},
                              {"drops", o.drops},       {"p50_us", Us(o.p50_ns)},
                              {"p99_us", Us(o.p99_ns)}, {"max_us", Us(o.max_ns)}};
  j["deadline_misses"] = {{"period", r.period_misses},
                          {"budget", r.budget_misses},
                          {"end_to_end", r.end_to_end_misses},
                          {"liveliness", r.liveliness_misses}};
  j["end_to_end"] = nlohmann::json::object();
  for (const auto& e : r.end_to_end)
    j["end_to_end"][e.name] = {{"from", e.from},
                               {"to", e.to},
                               {"budget_ms", Ms(e.budget_ns)},
                               {"count", e.count},
                               {"misses", e.misses},
                               {"unanswered", e.unanswered},
                               {"p50_ms", Ms(e.p50_ns)},
                               {"p99_ms", Ms(e.p99_ns)},
                               {"max_ms", Ms(e.max_ns)}};
  j["health_events"] = r.health_events;
  return j;
}

std::string ReportSummary(const RunReport& r) {
  std::string s = fmt::format(
      "run of {} (process {}, {} executor, {} clock): {:.3f} s wall, "
      "{:.3f} s clock, ended: {}\n",
      r.profile, r.process, r.mode, r.virtual_clock ? "virtual" : "steady", r.wall_time_s,
      r.clock_time_s, r.stop_reason);
  s += fmt::format("  {:<22} {:>9} {:>7} {:>7} {:>10} {:>10} {:>10}\n", "operator", "handled",
                   "errors", "drops", "p50 us", "p99 us", "max us");
  for (const auto& o : r.operators)
    s += fmt::format("  {:<22} {:>9} {:>7} {:>7} {:>10.1f} {:>10.1f} {:>10.1f}\n", o.name,
                     o.handled + o.timers, o.errors, o.drops, Us(o.p50_ns), Us(o.p99_ns),
                     Us(o.max_ns));
  s += "  topics:";
  for (const auto& t : r.topics) {
    if (t.messages == 0 && t.name.rfind("health.", 0) == 0) continue;
    s += fmt::format(" {}={}{}", t.name, t.messages,
                     t.drops ? fmt::format(" ({} dropped)", t.drops) : "");
  }
  s += "\n";
  s += fmt::format(
      "  deadline misses: period {}, budget {}, end-to-end {}, liveliness {}; health events {}\n",
      r.period_misses, r.budget_misses, r.end_to_end_misses, r.liveliness_misses, r.health_events);
  for (const auto& e : r.end_to_end)
    s += fmt::format(
        "  {} ({} -> {}): {} measured, p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms, "
        "budget {:.0f} ms, {} late, {} without response\n",
        e.name, e.from, e.to, e.count, Ms(e.p50_ns), Ms(e.p99_ns), Ms(e.max_ns), Ms(e.budget_ns),
        e.misses, e.unanswered);
  return s;
}

}  // namespace deixis::graph
