// `deixis replay` and `deixis inspect`.
#include "deploy/replay_command.h"

#include <flatbuffers/reflection.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "deploy/recognition_commands.h"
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
#ifdef DEIXIS_HAVE_FOXGLOVE
#include "graph/viz/visualize.h"
#endif
#include "deploy/cli_support.h"

namespace deixis::cli {

using graph::Contract;
using graph::Registry;

int Replay(const std::string& capture, const std::string& profile, bool system, bool update,
           double tolerance_ms, const std::string& json) {
  graph::GraphSpec spec;
  if (!LoadProfile(profile, &spec)) return 1;
  graph::ReplayOptions o;
  o.mode = system || update ? graph::ReplayMode::kSystem : graph::ReplayMode::kExact;
  o.update = update;
  if (tolerance_ms >= 0) {
    if (o.mode == graph::ReplayMode::kExact) {
      std::fprintf(stderr,
                   "deixis replay: --tolerance-ms is for a system replay (--system): an exact "
                   "replay has no time tolerance\n");
      return 2;
    }
    o.time_tolerance_ns = static_cast<int64_t>(tolerance_ms * 1e6);
  }
  graph::ReplayResult r;
  if (auto st = graph::Replay(capture, spec, Registry::Global(), o, &r); !st.ok()) {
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
  std::unique_ptr<mcap::Reader> r;
  if (auto st = mcap::Reader::Open(capture, &r); !st.ok()) {
    std::fprintf(stderr, "deixis inspect: %s\n", st.message().c_str());
    return 1;
  }
  // A topic's messages, or the gesture events, verified before they are read.
  auto messages_of = [&](const mcap::Channel& c, auto&& fn) -> bool {
    const auto it = c.metadata.find("type");
    const std::string type = it == c.metadata.end() ? "" : it->second;
    for (const auto& m : r->messages()) {
      if (m.channel_id != c.id) continue;
      graph::MessagePtr msg;
      if (auto st = graph::MessageFromBytes(type, m.data, &msg); !st.ok()) {
        std::fprintf(stderr, "deixis inspect: %s: topic %s message %u: %s\n", capture.c_str(),
                     c.topic.c_str(), m.sequence, st.message().c_str());
        return false;
      }
      fn(m, type, msg);
    }
    return true;
  };
  if (!topic.empty()) {
    const mcap::Channel* c = r->FindChannel(topic);
    if (c == nullptr) {
      std::fprintf(stderr, "deixis inspect: %s has no topic '%s'\n", capture.c_str(),
                   topic.c_str());
      return 1;
    }
    if (c->message_encoding == graph::kInvocationEncoding) {
      // An operator's invocation log: one JSON line per batch, its entries decoded.
      const auto it = c->metadata.find("inputs");
      const size_t ports =
          it == c->metadata.end() ? 0 : std::strtoul(it->second.c_str(), nullptr, 10);
      for (const auto& m : r->messages()) {
        if (m.channel_id != c->id) continue;
        std::vector<graph::Invocation> inv;
        if (auto st = graph::DecodeInvocations(m.data.data(), m.data.size(), ports, &inv);
            !st.ok()) {
          std::fprintf(stderr, "deixis inspect: %s: %s batch %u: %s\n", capture.c_str(),
                       topic.c_str(), m.sequence, st.message().c_str());
          return 1;
        }
        nlohmann::json entries = nlohmann::json::array();
        for (const auto& i : inv) {
          nlohmann::json e{{"kind", graph::InvocationKindName(i.kind)}, {"now_ns", i.now_ns}};
          if (i.kind == graph::InvocationKind::kInput) e["port"] = i.port, e["index"] = i.index;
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
    const bool read = messages_of(
        *c, [&](const mcap::Message& m, const std::string& type, const graph::MessagePtr& msg) {
          std::string text;
          if (auto st = graph::MessageToJson(type, msg->data(), &text); !st.ok()) ok = false;
          std::printf("{\"log_time\": %llu, \"message\": %s}\n",
                      static_cast<unsigned long long>(m.log_time), text.c_str());
        });
    return read && ok ? 0 : 1;
  }
  if (events) {
    for (const auto& c : r->channels()) {
      if (c.metadata.count("type") == 0 || c.metadata.at("type") != "GestureEvent") continue;
      if (!messages_of(c, [&](const mcap::Message&, const std::string&,
                              const graph::MessagePtr& msg) {
            const auto* g = msg->As<msg::GestureEvent>();
            std::printf("%s %s %s %u %u\n", c.topic.c_str(), msg::EnumNameGestureKind(g->gesture()),
                        msg::EnumNameArm(g->arm()), g->begin_frame(), g->end_frame());
          }))
        return 1;
    }
    return 0;
  }
  std::map<uint16_t, std::pair<uint64_t, uint64_t>> counts;  // channel -> messages, bytes
  // Every message is verified against the schema stored with its channel (flatbuffers reflection),
  // ours and Foxglove's alike.
  std::map<uint16_t, const mcap::Channel*> channel_of;
  for (const auto& c : r->channels()) channel_of[c.id] = &c;
  uint64_t bad = 0;
  for (const auto& m : r->messages()) {
    counts[m.channel_id].first++;
    counts[m.channel_id].second += m.data.size();
    const auto* c = channel_of.count(m.channel_id) ? channel_of[m.channel_id] : nullptr;
    const mcap::Schema* s = c ? r->FindSchema(c->schema_id) : nullptr;
    bool ok = false;
    std::string why;
    if (c != nullptr && c->message_encoding == graph::kInvocationEncoding) {
      // An invocation log has no schema: it must decode, with the inputs its operator has.
      size_t ports = 0;
      if (auto it = c->metadata.find("inputs"); it != c->metadata.end())
        ports = std::strtoul(it->second.c_str(), nullptr, 10);
      std::vector<graph::Invocation> inv;
      const Status st = graph::DecodeInvocations(m.data.data(), m.data.size(), ports, &inv);
      ok = st.ok();
      if (!ok) why = st.message();
    } else if (s != nullptr && s->encoding == "flatbuffer" && !s->data.empty()) {
      // A schema from the capture is checked before flatbuffers walks a message with it.
      if (graph::SchemaIsSound(s->data.data(), s->data.size(), &why)) {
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
    const mcap::Schema* s = r->FindSchema(c.schema_id);
    const bool log = c.message_encoding == graph::kInvocationEncoding;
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

}  // namespace deixis::cli
