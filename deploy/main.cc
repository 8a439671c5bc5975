// deixis: the command line (DESIGN.md section 9). Exit codes: 0 success, 1 a failed check or bad
// input (with a message saying what and where), 2 a usage error.
#include <flatbuffers/reflection.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "deploy/deploy_command.h"
#include "deploy/keys_command.h"
#include "deploy/profile_command.h"
#include "deploy/recognition_commands.h"
#include "deploy/segment_command.h"
#include "deploy/simulate_command.h"
#include "graph/capture.h"
#include "graph/executor.h"
#include "graph/invocation_log.h"
#include "graph/mcap.h"
#include "graph/message.h"
#include "graph/message_text.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "graph/replay.h"
#include "graph/report.h"
#include "operators/dialogue/dialogue_logic.h"
#ifdef DEIXIS_HAVE_FOXGLOVE
#include "graph/viz/visualize.h"
#endif
#include "operators/speech/speech.h"

namespace {

using deixis::graph::Contract;
using deixis::graph::Registry;

deixis::graph::Executor* g_running = nullptr;

void OnSignal(int) {
  if (g_running != nullptr) g_running->RequestStop();
}

bool WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path);
  if (!f) {
    std::fprintf(stderr, "deixis: cannot write %s\n", path.c_str());
    return false;
  }
  f << j.dump(2) << "\n";
  return static_cast<bool>(f);
}

bool Load(const std::string& path, deixis::graph::GraphSpec* spec) {
  std::vector<deixis::graph::ProfileError> errors;
  if (deixis::graph::LoadProfile(path, Registry::Global(), spec, &errors)) return true;
  for (const auto& e : errors) std::fprintf(stderr, "%s\n", e.ToString().c_str());
  std::fprintf(stderr, "deixis: %zu error%s in %s\n", errors.size(), errors.size() == 1 ? "" : "s",
               path.c_str());
  return false;
}

int Check(const std::string& path) {
  deixis::graph::GraphSpec spec;
  if (!Load(path, &spec)) return 1;
  size_t topics = 0;
  for (const auto& t : spec.topics) topics += t.producer >= 0;
  std::printf(
      "%s: ok: %zu operators, %zu topics, %zu processes on %zu hosts, %zu end-to-end "
      "deadlines\n",
      path.c_str(), spec.operators.size(), topics, spec.processes.size(), spec.hosts.size(),
      spec.end_to_end.size());
  return 0;
}

nlohmann::json ContractJson(const Contract& c) {
  nlohmann::json j{{"type", c.type}, {"doc", c.doc}};
  j["inputs"] = nlohmann::json::array();
  for (const auto& p : c.inputs)
    j["inputs"].push_back(
        {{"name", p.name}, {"type", p.type}, {"doc", p.doc}, {"optional", p.optional}});
  j["outputs"] = nlohmann::json::array();
  for (const auto& p : c.outputs)
    j["outputs"].push_back({{"name", p.name}, {"type", p.type}, {"doc", p.doc}});
  j["params"] = nlohmann::json::array();
  for (const auto& p : c.params) {
    nlohmann::json pj{{"name", p.name},
                      {"type", std::string(deixis::graph::ParamTypeName(p.type))},
                      {"default", deixis::graph::ParamValueToString(p.default_value)},
                      {"unit", p.unit},
                      {"doc", p.doc}};
    if (p.type == deixis::graph::ParamType::kInt || p.type == deixis::graph::ParamType::kDouble) {
      pj["min"] = p.min;
      pj["max"] = p.max;
    }
    if (!p.choices.empty()) pj["choices"] = p.choices;
    j["params"].push_back(pj);
  }
  return j;
}

int Describe(const std::string& json_path) {
  nlohmann::json all = nlohmann::json::array();
  for (const Contract* c : Registry::Global().All()) {
    all.push_back(ContractJson(*c));
    std::printf("%s\n  %s\n", c->type.c_str(), c->doc.c_str());
    for (const auto& p : c->inputs)
      std::printf("  in   %-14s %-16s %s%s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str(),
                  p.optional ? " (optional)" : "");
    for (const auto& p : c->outputs)
      std::printf("  out  %-14s %-16s %s\n", p.name.c_str(), p.type.c_str(), p.doc.c_str());
    for (const auto& p : c->params) {
      std::string range;
      if (p.type == deixis::graph::ParamType::kInt || p.type == deixis::graph::ParamType::kDouble)
        range = fmt::format(" [{:g}, {:g}]", p.min, p.max);
      if (!p.choices.empty()) range = fmt::format(" {{{}}}", fmt::join(p.choices, ", "));
      std::printf("  par  %-14s %-6s = %s%s%s  %s\n", p.name.c_str(),
                  std::string(deixis::graph::ParamTypeName(p.type)).c_str(),
                  deixis::graph::ParamValueToString(p.default_value).c_str(), range.c_str(),
                  p.unit.empty() ? "" : (" " + p.unit).c_str(), p.doc.c_str());
    }
    if (c->type == "dialogue") {
      // The state machine, from the table the code runs on.
      std::printf("  states and transitions:\n");
      for (const auto& t : deixis::dialogue::kTransitions)
        std::printf("    %-11s --%-20s--> %-11s %s\n", deixis::dialogue::StateName(t.from), t.event,
                    deixis::dialogue::StateName(t.to), t.does);
    }
    std::printf("\n");
  }
  if (!json_path.empty() && !WriteJson(json_path, all)) return 1;
  return 0;
}

int Run(const std::string& path, const std::string& process, bool fast, const std::string& report,
        double duration, bool quiet, std::string record_out = "",
        std::vector<std::string> record_topics = {}, bool visualize = false) {
  deixis::graph::GraphSpec spec;
  if (!Load(path, &spec)) return 1;
  deixis::graph::SteadyClock steady;
  deixis::graph::VirtualClock virt;
  deixis::graph::ExecutorOptions opt;
  opt.process = process;
  opt.duration_s = duration;
  opt.quiet = quiet;
  if (fast) {
    opt.mode = deixis::graph::ExecutorOptions::Mode::kSingle;
    opt.clock = &virt;
  } else {
    opt.mode = spec.executor.mode == "single" ? deixis::graph::ExecutorOptions::Mode::kSingle
                                              : deixis::graph::ExecutorOptions::Mode::kThreaded;
    opt.clock = &steady;
  }
  std::unique_ptr<deixis::graph::Executor> exec;
  if (auto st = deixis::graph::Executor::Create(spec, Registry::Global(), opt, &exec); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  // What happens, as it happens: gestures recognised, questions, decisions, robot commands.
  const int64_t t0 = opt.clock->NowNs();
  for (const auto& t : spec.topics) {
    auto clock = opt.clock;
    if (t.type == "RobotCommand") {
      exec->Tap(t.name,
                [t0, clock](const deixis::graph::MessagePtr& m) {
                  const auto* c = m->As<deixis::msg::RobotCommand>();
                  if (c == nullptr) return;
                  std::string what = deixis::msg::EnumNameRobotAction(c->action());
                  if (c->text()) what += fmt::format(" \"{}\"", c->text()->str());
                  if (c->goal() && c->action() != deixis::msg::RobotAction::Say &&
                      c->action() != deixis::msg::RobotAction::WaveBack &&
                      c->action() != deixis::msg::RobotAction::GetOff)
                    what += fmt::format(" to ({:.2f}, {:.2f}, {:.2f})", c->goal()->x(),
                                        c->goal()->y(), c->goal()->z());
                  std::printf("  %8.3f s  robot: %s\n", (clock->NowNs() - t0) / 1e9, what.c_str());
                  std::fflush(stdout);
                })
          .ok();
    } else if (t.type == "RobotStatus") {
      exec->Tap(t.name,
                [t0](const deixis::graph::MessagePtr& m) {
                  const auto* s = m->As<deixis::msg::RobotStatus>();
                  if (s != nullptr && s->state() == deixis::msg::RobotState::Completed &&
                      s->action() != deixis::msg::RobotAction::Say)
                    std::printf("  %8.3f s  robot: %s done\n", (s->header()->stamp_ns() - t0) / 1e9,
                                deixis::msg::EnumNameRobotAction(s->action()));
                  if (s == nullptr || s->state() != deixis::msg::RobotState::Refused) return;
                  std::printf("  %8.3f s  robot refused command %u: %s\n",
                              (s->header()->stamp_ns() - t0) / 1e9, s->command_id(),
                              s->detail() ? s->detail()->c_str() : "");
                })
          .ok();
    } else if (t.type == "Decision") {
      exec->Tap(t.name,
                [t0, clock](const deixis::graph::MessagePtr& m) {
                  const auto* d = m->As<deixis::msg::Decision>();
                  if (d == nullptr) return;
                  std::printf("  %8.3f s  decision: %s%s\n", (clock->NowNs() - t0) / 1e9,
                              deixis::msg::EnumNameDecisionOutcome(d->outcome()),
                              d->outcome() == deixis::msg::DecisionOutcome::Chosen
                                  ? fmt::format(" object {}", d->object_index()).c_str()
                                  : "");
                })
          .ok();
    }
  }
  for (const auto& t : spec.topics) {
    if (t.type != "TruthEvent") continue;
    exec->Tap(t.name,
              [t0](const deixis::graph::MessagePtr& m) {
                const auto* x = m->As<deixis::msg::TruthEvent>();
                if (x == nullptr || x->kind() == deixis::msg::TruthKind::Scene) return;
                const char* arm = x->arm() == deixis::msg::Arm::Left    ? " with the left arm"
                                  : x->arm() == deixis::msg::Arm::Right ? " with the right arm"
                                                                        : "";
                std::string what =
                    x->kind() == deixis::msg::TruthKind::Voice
                        ? fmt::format("said \"{}\"", x->text() ? x->text()->str() : "")
                        : fmt::format("{}{}", deixis::msg::EnumNameGestureKind(x->gesture()), arm);
                if (x->answer_to()) what += fmt::format(" (answering question {})", x->answer_to());
                std::printf("  %8.3f s  user %s, %.2f-%.2f s\n", (x->end_ns() - t0) / 1e9,
                            what.c_str(), (x->begin_ns() - t0) / 1e9, (x->end_ns() - t0) / 1e9);
                std::fflush(stdout);
              })
        .ok();
  }
  // With a simulated user, the run is scored like one of the paper's user tests (simulate does
  // the same over many users).
  deixis::eval::Episode episode;
  const bool has_truth = std::any_of(spec.topics.begin(), spec.topics.end(),
                                     [](const auto& t) { return t.type == "TruthEvent"; });
  if (has_truth) deixis::cli::AttachEpisode(*exec, spec, opt.clock, &episode);
  for (const auto& t : spec.topics) {
    if (t.type != "GestureEvent") continue;
    exec->Tap(t.name,
              [t0, name = t.name](const deixis::graph::MessagePtr& m) {
                const auto* g = m->As<deixis::msg::GestureEvent>();
                if (g == nullptr) return;
                const char* arm = g->arm() == deixis::msg::Arm::Left    ? " (left arm)"
                                  : g->arm() == deixis::msg::Arm::Right ? " (right arm)"
                                                                        : "";
                std::printf("  %8.3f s  %s: %s%s, frames %u-%u\n", (g->end_ns() - t0) / 1e9,
                            name.c_str(), deixis::msg::EnumNameGestureKind(g->gesture()), arm,
                            g->begin_frame(), g->end_frame());
                std::fflush(stdout);
              })
        .ok();
  }
  // Capture: `deixis record`, or the profile's `record:` section.
  if (record_out.empty() && spec.record.enabled) {
    record_out = spec.record.out;
    record_topics = spec.record.topics;
    visualize = spec.record.visualize;
  }
  std::unique_ptr<deixis::graph::Recorder> recorder;
  std::unique_ptr<deixis::graph::Visualization> viz;
  if (visualize) {
#ifdef DEIXIS_HAVE_FOXGLOVE
    viz = std::make_unique<deixis::viz::FoxgloveScene>();
#else
    std::fprintf(
        stderr,
        "deixis: this build has no visualization channels: Foxglove's schemas come from the npm "
        "package @foxglove/schemas, which deploy/install-deps.sh installs into build/node "
        "(then configure again)\n");
    return 1;
#endif
  }
  if (!record_out.empty()) {
    if (auto st = deixis::graph::Recorder::Start(*exec, spec, opt.clock, opt.clock->is_virtual(),
                                                 record_topics, record_out, &recorder, viz.get(),
                                                 spec.record.invocations);
        !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
  }
  g_running = exec.get();
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  deixis::Status st = exec->Run();
  g_running = nullptr;
  if (recorder) {
    if (auto rs = recorder->Finish(); !rs.ok()) {
      std::fprintf(stderr, "deixis: %s\n", rs.message().c_str());
      return 1;
    }
    std::printf("captured %llu messages to %s (invocation logs: %llu bytes)\n",
                static_cast<unsigned long long>(recorder->messages()), recorder->path().c_str(),
                static_cast<unsigned long long>(recorder->invocation_bytes()));
  }
  deixis::graph::RunReport r = exec->Report();
  if (has_truth && !episode.truth.empty()) {
    const deixis::eval::EpisodeScore sc = deixis::eval::ScoreEpisode(episode);
    std::printf("user test (gesture end, or a point's start, to the robot's response):\n");
    for (const auto& g : sc.gestures)
      std::printf("  %-9s %s%s\n", deixis::eval::GKindName(g.kind),
                  g.recognised ? "recognised" : "NOT recognised",
                  g.response_s ? fmt::format(", response {:+.2f} s", *g.response_s).c_str() : "");
    if (sc.utterances)
      std::printf("  voice     %d of %d answers understood\n", sc.utterances_understood,
                  sc.utterances);
    if (sc.attempted)
      std::printf("  object    %s%s%s\n",
                  sc.success ? "the right one shown" : ("failed: " + sc.failure).c_str(),
                  sc.pointing_error_m
                      ? fmt::format("; pointed {:.2f} m from it", *sc.pointing_error_m).c_str()
                      : "",
                  sc.detection_ms
                      ? fmt::format("; candidates in {:.1f} ms", *sc.detection_ms).c_str()
                      : "");
  }
  std::printf("%s", deixis::graph::ReportSummary(r).c_str());
  if (!report.empty() && !WriteJson(report, deixis::graph::ReportToJson(r))) return 1;
  if (!st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  return 0;
}

int ReplayCommand(const std::string& capture, const std::string& profile, bool system, bool update,
                  double tolerance_ms, const std::string& json) {
  deixis::graph::GraphSpec spec;
  if (!Load(profile, &spec)) return 1;
  deixis::graph::ReplayOptions o;
  o.mode =
      system || update ? deixis::graph::ReplayMode::kSystem : deixis::graph::ReplayMode::kExact;
  o.update = update;
  if (tolerance_ms >= 0) {
    if (o.mode == deixis::graph::ReplayMode::kExact) {
      std::fprintf(stderr,
                   "deixis replay: --tolerance-ms is for a system replay (--system): an exact "
                   "replay has no time tolerance\n");
      return 2;
    }
    o.time_tolerance_ns = static_cast<int64_t>(tolerance_ms * 1e6);
  }
  deixis::graph::ReplayResult r;
  if (auto st = deixis::graph::Replay(capture, spec, Registry::Global(), o, &r); !st.ok()) {
    std::fprintf(stderr, "deixis replay: %s\n", st.message().c_str());
    return 1;
  }
  const double speed = r.wall_s > 0 ? r.capture_s / r.wall_s : 0;
  const std::string made = fmt::format("{} clock{}", r.capture_clock,
                                       r.capture_mode.empty() ? "" : ", " + r.capture_mode);
  if (r.mode == "exact") {
    std::printf(
        "exact replay of %s (%s%s) through %s: %zu operators driven by their %zu recorded "
        "invocations (log %llu "
        "bytes), reading %zu captured messages; %zu outputs compared on %zu topics; %.2f s of "
        "capture in %.3f s "
        "(%.0fx real time; %.0fx after the %.3f s of opening the operators); byte for byte, "
        "masked: "
        "header.trace; no time tolerance\n",
        capture.c_str(), made.c_str(), r.process.empty() ? "" : (", process " + r.process).c_str(),
        profile.c_str(), r.operators, r.invocations, static_cast<unsigned long long>(r.log_bytes),
        r.inputs, r.compared, r.per_topic.size(), r.capture_s, r.wall_s, speed,
        r.wall_s > r.open_s ? r.capture_s / (r.wall_s - r.open_s) : 0, r.open_s);
  } else {
    std::printf(
        "system replay of %s (%s) through %s: %zu input messages on %zu topics, %zu outputs "
        "compared on %zu "
        "topics; %.2f s of capture in %.3f s (%.0fx real time); masked: header.trace; %s\n",
        capture.c_str(), made.c_str(), profile.c_str(), r.inputs, r.input_topics.size(), r.compared,
        r.per_topic.size(), r.capture_s, r.wall_s, speed,
        r.tolerance_ns < 0
            ? fmt::format("times measured, not compared: {} messages shifted, by up to {:.3f} ms",
                          r.time_shifted, r.max_time_shift_ns / 1e6)
                  .c_str()
            : fmt::format("time tolerance {:.3f} ms", r.tolerance_ns / 1e6).c_str());
  }
  for (const auto& [topic, n] : r.per_topic) std::printf("  %-22s %zu\n", topic.c_str(), n);
  nlohmann::json j{{"capture", capture},
                   {"profile", profile},
                   {"mode", r.mode},
                   {"inputs", r.inputs},
                   {"compared", r.compared},
                   {"capture_s", r.capture_s},
                   {"wall_s", r.wall_s},
                   {"speed", speed},
                   {"tolerance_ms", r.tolerance_ns < 0 ? nlohmann::json(nullptr)
                                                       : nlohmann::json(r.tolerance_ns / 1e6)},
                   {"updated", update},
                   {"per_topic", r.per_topic},
                   {"capture_clock", r.capture_clock}};
  if (r.mode == "exact") {
    j["operators"] = r.operators;
    j["invocations"] = r.invocations;
    j["log_bytes"] = r.log_bytes;
    j["open_s"] = r.open_s;
    j["process"] = r.process;
  } else {
    j["time_shifted"] = r.time_shifted;
    j["max_time_shift_ms"] = r.max_time_shift_ns / 1e6;
  }
  if (r.first && !update) {
    const auto& d = *r.first;
    std::printf(
        "DIFFERENT: %stopic %s, message seq %llu (#%zu), field %s: capture %s, replay %s%s\n",
        d.op.empty() ? "" : ("operator " + d.op + ", ").c_str(), d.topic.c_str(),
        static_cast<unsigned long long>(d.seq), d.index, d.field.field.c_str(),
        d.field.expected.c_str(), d.field.got.c_str(),
        d.invocation.empty() ? "" : ("; made by invocation " + d.invocation).c_str());
    j["first_difference"] = {{"topic", d.topic},
                             {"seq", d.seq},
                             {"index", d.index},
                             {"field", d.field.field},
                             {"capture", d.field.expected},
                             {"replay", d.field.got}};
    if (!d.op.empty()) j["first_difference"]["operator"] = d.op;
    if (!d.invocation.empty()) j["first_difference"]["invocation"] = d.invocation;
  } else {
    std::printf(update ? "updated: the capture now holds this replay's outputs\n" : "identical\n");
    j["first_difference"] = nullptr;
  }
  if (!json.empty() && !WriteJson(json, j)) return 1;
  return r.first && !update ? 1 : 0;
}

int Inspect(const std::string& capture, const std::string& json, const std::string& topic,
            bool events) {
  std::unique_ptr<deixis::mcap::Reader> r;
  if (auto st = deixis::mcap::Reader::Open(capture, &r); !st.ok()) {
    std::fprintf(stderr, "deixis inspect: %s\n", st.message().c_str());
    return 1;
  }
  // A topic's messages, or the gesture events, verified before they are read.
  auto messages_of = [&](const deixis::mcap::Channel& c, auto&& fn) -> bool {
    const auto it = c.metadata.find("type");
    const std::string type = it == c.metadata.end() ? "" : it->second;
    for (const auto& m : r->messages()) {
      if (m.channel_id != c.id) continue;
      deixis::graph::MessagePtr msg;
      if (auto st = deixis::graph::MessageFromBytes(type, m.data, &msg); !st.ok()) {
        std::fprintf(stderr, "deixis inspect: %s: topic %s message %u: %s\n", capture.c_str(),
                     c.topic.c_str(), m.sequence, st.message().c_str());
        return false;
      }
      fn(m, type, msg);
    }
    return true;
  };
  if (!topic.empty()) {
    const deixis::mcap::Channel* c = r->FindChannel(topic);
    if (c == nullptr) {
      std::fprintf(stderr, "deixis inspect: %s has no topic '%s'\n", capture.c_str(),
                   topic.c_str());
      return 1;
    }
    if (c->message_encoding == deixis::graph::kInvocationEncoding) {
      // An operator's invocation log: one JSON line per batch, its entries decoded.
      const auto it = c->metadata.find("inputs");
      const size_t ports =
          it == c->metadata.end() ? 0 : std::strtoul(it->second.c_str(), nullptr, 10);
      for (const auto& m : r->messages()) {
        if (m.channel_id != c->id) continue;
        std::vector<deixis::graph::Invocation> inv;
        if (auto st = deixis::graph::DecodeInvocations(m.data.data(), m.data.size(), ports, &inv);
            !st.ok()) {
          std::fprintf(stderr, "deixis inspect: %s: %s batch %u: %s\n", capture.c_str(),
                       topic.c_str(), m.sequence, st.message().c_str());
          return 1;
        }
        nlohmann::json entries = nlohmann::json::array();
        for (const auto& i : inv) {
          nlohmann::json e{{"kind", deixis::graph::InvocationKindName(i.kind)},
                           {"now_ns", i.now_ns}};
          if (i.kind == deixis::graph::InvocationKind::kInput)
            e["port"] = i.port, e["index"] = i.index;
          entries.push_back(e);
        }
        std::printf("%s\n",
                    nlohmann::json{
                        {"log_time", m.log_time}, {"batch", m.sequence}, {"invocations", entries}}
                        .dump()
                        .c_str());
      }
      return 0;
    }
    bool ok = true;
    const bool read = messages_of(*c, [&](const deixis::mcap::Message& m, const std::string& type,
                                          const deixis::graph::MessagePtr& msg) {
      std::string text;
      if (auto st = deixis::graph::MessageToJson(type, msg->data(), &text); !st.ok()) ok = false;
      std::printf("{\"log_time\": %llu, \"message\": %s}\n",
                  static_cast<unsigned long long>(m.log_time), text.c_str());
    });
    return read && ok ? 0 : 1;
  }
  if (events) {
    for (const auto& c : r->channels()) {
      if (c.metadata.count("type") == 0 || c.metadata.at("type") != "GestureEvent") continue;
      if (!messages_of(c, [&](const deixis::mcap::Message&, const std::string&,
                              const deixis::graph::MessagePtr& msg) {
            const auto* g = msg->As<deixis::msg::GestureEvent>();
            std::printf("%s %s %s %u %u\n", c.topic.c_str(),
                        deixis::msg::EnumNameGestureKind(g->gesture()),
                        deixis::msg::EnumNameArm(g->arm()), g->begin_frame(), g->end_frame());
          }))
        return 1;
    }
    return 0;
  }
  std::map<uint16_t, std::pair<uint64_t, uint64_t>> counts;  // channel -> messages, bytes
  // Every message is verified against the schema stored with its channel (flatbuffers reflection),
  // ours and Foxglove's alike.
  std::map<uint16_t, const deixis::mcap::Channel*> channel_of;
  for (const auto& c : r->channels()) channel_of[c.id] = &c;
  uint64_t bad = 0;
  for (const auto& m : r->messages()) {
    counts[m.channel_id].first++;
    counts[m.channel_id].second += m.data.size();
    const auto* c = channel_of.count(m.channel_id) ? channel_of[m.channel_id] : nullptr;
    const deixis::mcap::Schema* s = c ? r->FindSchema(c->schema_id) : nullptr;
    bool ok = false;
    std::string why;
    if (c != nullptr && c->message_encoding == deixis::graph::kInvocationEncoding) {
      // An invocation log has no schema: it must decode, with the inputs its operator has.
      size_t ports = 0;
      if (auto it = c->metadata.find("inputs"); it != c->metadata.end())
        ports = std::strtoul(it->second.c_str(), nullptr, 10);
      std::vector<deixis::graph::Invocation> inv;
      const deixis::Status st =
          deixis::graph::DecodeInvocations(m.data.data(), m.data.size(), ports, &inv);
      ok = st.ok();
      if (!ok) why = st.message();
    } else if (s != nullptr && s->encoding == "flatbuffer" && !s->data.empty()) {
      // A schema from the capture is checked before flatbuffers walks a message with it.
      if (deixis::graph::SchemaIsSound(s->data.data(), s->data.size(), &why)) {
        const reflection::Schema* schema = reflection::GetSchema(s->data.data());
        ok = flatbuffers::Verify(*schema, *schema->root_table(), m.data.data(), m.data.size());
      }
    }
    if (!ok && bad++ == 0)
      std::fprintf(
          stderr,
          "deixis inspect: %s: message %u of channel %s does not verify against its schema%s%s\n",
          capture.c_str(), m.sequence, c ? c->topic.c_str() : "?", why.empty() ? "" : ": ",
          why.c_str());
  }
  const double span = r->messages().empty()
                          ? 0
                          : (r->messages().back().log_time - r->messages().front().log_time) / 1e9;
  std::printf("%s: %zu messages on %zu channels in %llu chunks, %.3f s; %s%s%s\n", capture.c_str(),
              r->messages().size(), r->channels().size(),
              static_cast<unsigned long long>(r->chunks()), span,
              bad ? fmt::format("{} messages do NOT verify against their schemas", bad).c_str()
                  : "every message verifies against its schema",
              r->truncated() ? "; INCOMPLETE: " : "", r->truncated() ? r->note().c_str() : "");
  nlohmann::json j{{"file", capture}, {"messages", r->messages().size()}, {"chunks", r->chunks()},
                   {"span_s", span},  {"complete", !r->truncated()},      {"unverified", bad}};
  j["channels"] = nlohmann::json::object();
  for (const auto& c : r->channels()) {
    const auto n = counts[c.id];
    const deixis::mcap::Schema* s = r->FindSchema(c.schema_id);
    const bool log = c.message_encoding == deixis::graph::kInvocationEncoding;
    std::printf("  %-22s %-18s %7llu messages %11llu bytes\n", c.topic.c_str(),
                log ? "invocation log"
                : s ? s->name.c_str()
                    : "?",
                static_cast<unsigned long long>(n.first),
                static_cast<unsigned long long>(n.second));
    j["channels"][c.topic] = {{"schema", s ? s->name : ""},
                              {"encoding", c.message_encoding},
                              {"messages", n.first},
                              {"bytes", n.second}};
  }
  if (!json.empty() && !WriteJson(json, j)) return 1;
  return bad ? 1 : 0;
}

// Yes/no answers from WAV files, with the recogniser the graph's speech_input uses.
int Listen(const std::vector<std::string>& wavs, const std::string& model,
           const std::string& json) {
  std::unique_ptr<deixis::speech::YesNoRecognizer> rec;
  if (auto st = deixis::speech::YesNoRecognizer::Create(model, &rec); !st.ok()) {
    std::fprintf(stderr, "deixis listen: %s\n", st.message().c_str());
    return 1;
  }
  nlohmann::json out = nlohmann::json::array();
  int bad = 0;
  for (const auto& path : wavs) {
    deixis::speech::Audio a;
    if (auto st = deixis::speech::ReadWav(path, &a); !st.ok()) {
      std::fprintf(stderr, "deixis listen: %s\n", st.message().c_str());
      ++bad;
      continue;
    }
    const auto r = rec->Recognize(deixis::speech::Resample(a.samples, a.rate, 16000));
    std::printf("%s: %s (confidence %.2f, heard \"%s\")\n", path.c_str(),
                deixis::speech::AnswerName(r.answer), r.confidence, r.hypothesis.c_str());
    out.push_back({{"file", path},
                   {"answer", deixis::speech::AnswerName(r.answer)},
                   {"confidence", r.confidence},
                   {"hypothesis", r.hypothesis}});
  }
  if (!json.empty() && !WriteJson(json, out)) return 1;
  return bad ? 1 : 0;
}

}  // namespace

// A run's length: finite, positive, at most 1e7 s (CLI::Range lets NaN through).
const CLI::Validator kDuration(
    [](const std::string& v) -> std::string {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !std::isfinite(d) || d <= 0 || d > 1e7)
        return "a number of seconds in (0, 1e7], got '" + v + "'";
      return "";
    },
    "SECONDS");

int Main(int argc, char** argv) {
  CLI::App app{"deixis: real-time gesture-based human-robot interaction"};
  app.require_subcommand(1);

  std::string profile, process, report, json;
  bool fast = false, quiet = false;
  double duration = -1;

  auto* check = app.add_subcommand("check", "validate a profile; FILE:LINE: message per error");
  check->add_option("PROFILE", profile, "profile YAML")->required();

  auto* describe = app.add_subcommand("describe", "every registered operator with its contract");
  describe->add_option("--json", json, "also write the contracts as JSON");

  auto* run = app.add_subcommand("run", "run the graph (or one process of it)");
  run->add_option("PROFILE", profile, "profile YAML")->required();
  run->add_option("--process", process, "run only the operators placed in this process");
  run->add_flag("--fast", fast, "virtual clock, single thread: as fast as the machine allows");
  run->add_option("--report", report, "write the run report as JSON");
  run->add_option("--duration", duration, "stop after this many seconds of (clock) time")
      ->check(kDuration);
  run->add_flag("--quiet", quiet, "do not print health events");

  deixis::cli::TrainArgs train_args;
  auto* train = app.add_subcommand("train", "LOSOCV grid search of the recognisers' parameters");
  train
      ->add_option("--data", train_args.data,
                   "dataset folders (layout of ../shared/data/hr2i_hupba)")
      ->required()
      ->expected(1, -1);
  train->add_option("--out", train_args.out, "write the chosen parameters here")->required();
  train->add_option("--models", train_args.models,
                    "folder with the reference recordings (default: hr2i_extras beside the data)");
  train->add_option("--grid", train_args.grid, "override a range: NAME=FROM:TO:STEP or NAME=VALUE")
      ->expected(0, -1);
  train->add_flag("--no-cv", train_args.no_cv, "skip the leave-one-subject-out folds");
  train
      ->add_option("--face-method", train_args.face_method,
                   "paper (eq. 1 + DTW) or swings (head oscillation)")
      ->check(CLI::IsMember({"paper", "swings"}));
  train
      ->add_option("--wave-method", train_args.wave_method,
                   "dtw (the paper), swings (hand oscillation) or both")
      ->check(CLI::IsMember({"dtw", "swings", "both"}));
  train
      ->add_option("--select", train_args.select,
                   "best (the paper: the best configuration) or plateau (the best mean over it and "
                   "its grid neighbours)")
      ->check(CLI::IsMember({"best", "plateau"}));
  train->add_flag("--normalize-wave", train_args.normalize_wave, "divide δw by the arm length");
  train->add_option("--json", train_args.json, "write the figures as JSON");
  train->add_option("--plots", train_args.plots,
                    "write the two Fig. 8 plots (SVG) into this folder");

  deixis::cli::EvalArgs eval_args;
  auto* evalc = app.add_subcommand("eval", "F1 / Jaccard per gesture on labelled recordings");
  evalc->add_option("--data", eval_args.data, "dataset folders")->required()->expected(1, -1);
  evalc->add_option("--params", eval_args.params, "parameters written by deixis train")->required();
  evalc->add_option("--json", eval_args.json, "write the figures as JSON");
  evalc->add_option("--plots", eval_args.plots,
                    "write the two Fig. 8 plots (SVG) into this folder");

  deixis::cli::StatsArgs stats_args;
  auto* stats =
      app.add_subcommand("gesture-stats", "how people perform the gestures in labelled recordings");
  stats->add_option("--data", stats_args.data, "dataset folders")->required()->expected(1, -1);
  stats->add_option("--json", stats_args.json, "write the figures as JSON");
  stats->add_option("--population", stats_args.population,
                    "write the simulated users' population (figures and wave styles) to this file");

  deixis::cli::ModelArgs model_args;
  auto* model =
      app.add_subcommand("model", "build a gesture's reference model from a labelled example");
  model->add_option("--from", model_args.from, "a skeleton CSV (with _faces.csv for nod/negate)")
      ->required();
  model->add_option("--gesture", model_args.gesture, "wave, nod or negate")->required();
  model->add_option("--into", model_args.into, "the parameter file whose model it replaces")
      ->required();
  model->add_option("--begin", model_args.begin, "first frame of the example (1-based)");
  model->add_option("--end", model_args.end, "last frame of the example (1-based)");

  deixis::cli::SegmentArgs seg_args;
  deixis::cli::SimulateOptions sim_opt;
  // The embedded default: from the checkout one stands in, else the one this program was built
  // from.
  sim_opt.profile = std::filesystem::exists("profiles/sim.yaml") ? "profiles/sim.yaml"
                                                                 : DEIXIS_SOURCE_DIR
                        "/profiles/sim.yaml";
  auto* simulate = app.add_subcommand(
      "simulate", "Monte-Carlo user tests in simulation: the paper's Tables 2 and 3");
  simulate->add_option("--users", sim_opt.users,
                       "simulated users (default 30, as the paper's tests)");
  simulate->add_option("--seed", sim_opt.seed, "the same seed gives the same users and results");
  simulate->add_option("--profile", sim_opt.profile,
                       "the graph to run them through (default profiles/sim.yaml)");
  simulate->add_option("--out", sim_opt.out_dir,
                       "where each user's scenario, profile and ground truth go");
  simulate
      ->add_option("--voice-share", sim_opt.voice_share,
                   "share of users answering by voice (default 0.25)")
      ->check(CLI::Range(0.0, 1.0));
  simulate->add_option("--threads", sim_opt.threads, "users run in parallel (default: the cores)");
  simulate->add_option("--json", sim_opt.json, "write the figures as JSON");
  sim_opt.population = std::filesystem::exists("profiles/scenarios/population.yaml")
                           ? "profiles/scenarios/population.yaml"
                           : DEIXIS_SOURCE_DIR "/profiles/scenarios/population.yaml";
  simulate->add_option(
      "--population", sim_opt.population,
      "who the users are: figures and wave styles from deixis gesture-stats --population "
      "(default profiles/scenarios/population.yaml)");
  std::string rec_profile, rec_out, rec_topics, rec_report, rec_process;
  bool rec_fast = false, rec_visualize = false;
  double rec_duration = -1;
  auto* record = app.add_subcommand("record", "run the graph and capture its messages to MCAP");
  record->add_option("PROFILE", rec_profile, "profile YAML")->required();
  record->add_option("--out", rec_out, "the capture (.mcap)")->required();
  record->add_option("--topics", rec_topics, "comma-separated topics (default: all)");
  record->add_option("--process", rec_process,
                     "run and capture only this process of a multi-process profile");
  record->add_flag("--fast", rec_fast, "virtual clock, single thread");
  record->add_option("--duration", rec_duration, "stop after this many seconds of (clock) time")
      ->check(kDuration);
  record->add_option("--report", rec_report, "write the run report as JSON");
  record->add_flag("--visualize", rec_visualize,
                   "add Foxglove channels: skeleton, floor, pointing ray, objects, depth cloud");
  std::string rp_capture, rp_profile, rp_json;
  bool rp_update = false, rp_system = false;
  double rp_tolerance_ms = -1;
  auto* replay = app.add_subcommand(
      "replay", "feed a capture's sources to the graph and compare every output");
  replay->add_option("CAPTURE", rp_capture, "the capture (.mcap)")->required();
  replay->add_option("PROFILE", rp_profile, "profile YAML")->required();
  replay->add_flag("--system", rp_system,
                   "re-drive the capture's sources through the graph, scheduled afresh (default: "
                   "exact, each operator "
                   "driven by its recorded invocations)");
  replay->add_flag("--update", rp_update,
                   "rewrite the capture's outputs with a system replay's (implies --system)");
  replay->add_option(
      "--tolerance-ms", rp_tolerance_ms,
      "system replay: times (*_ns fields) may differ by this much (default: 0 for a virtual-clock "
      "capture; for a live one times are measured, not compared)");
  replay->add_option("--json", rp_json, "write the summary as JSON");
  std::string dep_profile, dep_host;
  bool dep_print = false;
  auto* deploy = app.add_subcommand("deploy", "start (or print) what runs on one host, supervised");
  deploy->add_option("PROFILE", dep_profile, "profile YAML")->required();
  deploy->add_option("--host", dep_host, "the host, as the profile names it")->required();
  deploy->add_flag("--print", dep_print,
                   "print the processes and the generated Cyclone DDS and RouDi configurations");
  std::string keys_profile, keys_out;
  bool keys_force = false;
  auto* keys = app.add_subcommand(
      "keys", "make a system's DDS Security CA, host identities, governance and permissions");
  keys->add_option("PROFILE", keys_profile,
                   "profile YAML (its hosts, processes, topics and domain)")
      ->required();
  keys->add_option("--out", keys_out,
                   "the folder to write them to (the profile's transport: {security: DIR})")
      ->required();
  keys->add_flag("--force", keys_force, "make a new CA even if the folder holds one");
  deixis::cli::ProfileOptions prof;
  auto* profilec = app.add_subcommand(
      "profile", "a latency profiling run: percentiles, Chrome trace, HTML report");
  profilec->add_option("PROFILE", prof.profile, "profile YAML")->required();
  profilec->add_option("--out", prof.out_dir, "folder for profile.json, trace.json and report.html")
      ->required();
  profilec->add_option("--duration", prof.duration_s, "stop after this many seconds")
      ->check(kDuration);
  profilec->add_option("--process", prof.process,
                       "profile only the operators placed in this process");
  std::string in_capture, in_json, in_topic;
  bool in_events = false;
  auto* inspect = app.add_subcommand("inspect", "channels, messages and time span of a capture");
  inspect->add_option("CAPTURE", in_capture, "the capture (.mcap)")->required();
  inspect->add_option("--json", in_json, "write it as JSON");
  inspect->add_option("--topic", in_topic,
                      "print that topic's messages, one JSON line each (log time, message)");
  inspect->add_flag("--events", in_events,
                    "print the recognised gestures: topic gesture arm begin_frame end_frame");
  std::vector<std::string> listen_wavs;
  std::string listen_json, listen_model = deixis::speech::kDefaultModelDir;
  auto* listen =
      app.add_subcommand("listen", "yes/no answers in WAV recordings, recognised by pocketsphinx");
  listen->add_option("WAV", listen_wavs, "16-bit PCM WAV files (any rate: resampled to 16 kHz)")
      ->required();
  listen->add_option("--model", listen_model, "pocketsphinx acoustic model folder");
  listen->add_option("--json", listen_json, "write the answers as JSON");
  auto* segment =
      app.add_subcommand("segment", "the plane and object clusters of one PCD file or depth image");
  segment->add_option("CLOUD", seg_args.cloud, "a .pcd file or a 16-bit depth .tiff (mm)")
      ->required();
  segment->add_option("--target", seg_args.target,
                      "X,Y,Z: only cluster within --radius of it (m, y up)");
  segment->add_option("--radius", seg_args.radius, "m (default 0.55)");
  segment->add_option("--tolerance", seg_args.tolerance,
                      "d_th of the clustering, m (default 0.02)");
  segment->add_option("--threshold", seg_args.threshold,
                      "plane inlier distance, m (default 0.015)");
  segment->add_option(
      "--max-tilt", seg_args.max_tilt,
      "largest angle of the plane's normal to the y axis, deg (default 90: the dominant plane)");
  segment->add_option("--min-points", seg_args.min_points, "smallest cluster (default 50)");
  segment->add_option("--intrinsics", seg_args.intrinsics, "fx,fy,cx,cy for a depth image");
  segment->add_option(
      "--json", seg_args.json,
      "write the result as JSON (per cluster its point indices in the file's order)");
  segment->add_option(
      "--method", seg_args.method,
      "euclidean (the paper's clustering) or organized (separates touching objects; default)");
  segment->add_option("--concave-deg", seg_args.concave_deg,
                      "organized: a concave crease sharper than this separates (default 25)");
  deixis::cli::SegmentScoreArgs score_args;
  auto* segscore = app.add_subcommand(
      "segment-score",
      "score both segmentation methods on a folder of labelled mOSD scenes, per category");
  segscore->add_option("DIR", score_args.dir, "a folder of labelled .pcd scenes (mOSD layout)")
      ->required();
  segscore->add_option("--method", score_args.method, "euclidean, organized or both (default)");
  segscore->add_option("--categories", score_args.categories,
                       "scene<TAB>category lines (default: the folder's PROVENANCE.md table)");
  segscore->add_option("--concave-deg", score_args.concave_deg,
                       "organized: crease angle, deg (default 25)");
  segscore->add_flag("--scenes", score_args.per_scene, "also print every scene");
  segscore->add_option("--json", score_args.json, "write the figures as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*check) return Check(profile);
  if (*describe) return Describe(json);
  if (*run) return Run(profile, process, fast, report, duration, quiet);
  if (*record) {
    std::vector<std::string> topics;
    for (size_t a = 0; a < rec_topics.size();) {
      size_t b = rec_topics.find(',', a);
      if (b == std::string::npos) b = rec_topics.size();
      if (b > a) topics.push_back(rec_topics.substr(a, b - a));
      a = b + 1;
    }
    return Run(rec_profile, rec_process, rec_fast, rec_report, rec_duration, true, rec_out, topics,
               rec_visualize);
  }
  if (*replay)
    return ReplayCommand(rp_capture, rp_profile, rp_system, rp_update, rp_tolerance_ms, rp_json);
  if (*profilec) return deixis::cli::Profile(prof);
  if (*deploy)
    return deixis::cli::Deploy(dep_profile, dep_host, dep_print,
                               std::filesystem::canonical("/proc/self/exe").string());
  if (*inspect) return Inspect(in_capture, in_json, in_topic, in_events);
  if (*keys) return deixis::cli::Keys(keys_profile, keys_out, keys_force);
  if (*train) return deixis::cli::Train(train_args);
  if (*evalc) return deixis::cli::Eval(eval_args);
  if (*model) return deixis::cli::Model(model_args);
  if (*stats) return deixis::cli::GestureStats(stats_args);
  if (*segment) return deixis::cli::Segment(seg_args);
  if (*segscore) return deixis::cli::SegmentScore(score_args);
  if (*simulate) return deixis::cli::Simulate(sim_opt);
  if (*listen) return Listen(listen_wavs, listen_model, listen_json);
  return 2;
}

// Whatever escapes a command (a bug, or input that a reader did not check) ends the program with
// what it was and exit code 1, never an abort.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "deixis: out of memory (an input declaring a size far larger than it holds?)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deixis: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "deixis: unexpected error\n");
  }
  return 1;
}
