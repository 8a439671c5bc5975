// `deixis run` (and `deixis record`, which is a run with a capture).
#include "deploy/run_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "deploy/cli_support.h"
#include "deploy/simulate_command.h"
#include "graph/capture.h"
#include "graph/executor.h"
#include "graph/message.h"
#include "graph/profile.h"
#include "graph/registry.h"
#include "graph/report.h"
#ifdef DEIXIS_HAVE_FOXGLOVE
#include "graph/viz/visualize.h"
#endif

namespace deixis::cli {

using graph::Contract;
using graph::Registry;

int Run(const std::string& path, const std::string& process, bool fast, const std::string& report,
        double duration, bool quiet, std::string record_out, std::vector<std::string> record_topics,
        bool visualize) {
  graph::GraphSpec spec;
  if (!LoadProfile(path, &spec)) return 1;
  RunClocks clocks;
  graph::ExecutorOptions opt = RunOptions(spec, fast, &clocks);
  opt.process = process;
  opt.duration_s = duration;
  opt.quiet = quiet;
  std::unique_ptr<graph::Executor> exec;
  if (auto st = graph::Executor::Create(spec, Registry::Global(), opt, &exec); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  // What happens, as it happens: gestures recognised, questions, decisions, robot commands.
  const int64_t t0 = opt.clock->NowNs();
  for (const auto& t : spec.topics) {
    auto clock = opt.clock;
    if (t.type == "RobotCommand") {
      exec->Tap(t.name,
                [t0, clock](const graph::MessagePtr& m) {
                  const auto* c = m->As<msg::RobotCommand>();
                  if (c == nullptr) return;
                  std::string what = msg::EnumNameRobotAction(c->action());
                  if (c->text()) what += fmt::format(" \"{}\"", c->text()->str());
                  if (c->goal() && c->action() != msg::RobotAction::Say &&
                      c->action() != msg::RobotAction::WaveBack &&
                      c->action() != msg::RobotAction::GetOff)
                    what += fmt::format(" to ({:.2f}, {:.2f}, {:.2f})", c->goal()->x(),
                                        c->goal()->y(), c->goal()->z());
                  std::printf("  %8.3f s  robot: %s\n", (clock->NowNs() - t0) / 1e9, what.c_str());
                  std::fflush(stdout);
                })
          .ok();
    } else if (t.type == "RobotStatus") {
      exec->Tap(t.name,
                [t0](const graph::MessagePtr& m) {
                  const auto* s = m->As<msg::RobotStatus>();
                  if (s != nullptr && s->state() == msg::RobotState::Completed &&
                      s->action() != msg::RobotAction::Say)
                    std::printf("  %8.3f s  robot: %s done\n", (s->header()->stamp_ns() - t0) / 1e9,
                                msg::EnumNameRobotAction(s->action()));
                  if (s != nullptr && s->state() == msg::RobotState::Failed)
                    std::printf("  %8.3f s  robot: %s failed: %s\n",
                                (s->header()->stamp_ns() - t0) / 1e9,
                                msg::EnumNameRobotAction(s->action()),
                                s->detail() ? s->detail()->c_str() : "");
                  if (s == nullptr || s->state() != msg::RobotState::Refused) return;
                  std::printf("  %8.3f s  robot refused command %u: %s\n",
                              (s->header()->stamp_ns() - t0) / 1e9, s->command_id(),
                              s->detail() ? s->detail()->c_str() : "");
                })
          .ok();
    } else if (t.type == "Decision") {
      exec->Tap(t.name,
                [t0, clock](const graph::MessagePtr& m) {
                  const auto* d = m->As<msg::Decision>();
                  if (d == nullptr) return;
                  std::printf("  %8.3f s  decision: %s%s\n", (clock->NowNs() - t0) / 1e9,
                              msg::EnumNameDecisionOutcome(d->outcome()),
                              d->outcome() == msg::DecisionOutcome::Chosen
                                  ? fmt::format(" object {}", d->object_index()).c_str()
                                  : "");
                })
          .ok();
    }
  }
  for (const auto& t : spec.topics) {
    if (t.type != "TruthEvent") continue;
    exec->Tap(t.name,
              [t0](const graph::MessagePtr& m) {
                const auto* x = m->As<msg::TruthEvent>();
                if (x == nullptr || x->kind() == msg::TruthKind::Scene) return;
                const char* arm = x->arm() == msg::Arm::Left    ? " with the left arm"
                                  : x->arm() == msg::Arm::Right ? " with the right arm"
                                                                : "";
                std::string what =
                    x->kind() == msg::TruthKind::Voice
                        ? fmt::format("said \"{}\"", x->text() ? x->text()->str() : "")
                        : fmt::format("{}{}", msg::EnumNameGestureKind(x->gesture()), arm);
                if (x->answer_to()) what += fmt::format(" (answering question {})", x->answer_to());
                std::printf("  %8.3f s  user %s, %.2f-%.2f s\n", (x->end_ns() - t0) / 1e9,
                            what.c_str(), (x->begin_ns() - t0) / 1e9, (x->end_ns() - t0) / 1e9);
                std::fflush(stdout);
              })
        .ok();
  }
  // With a simulated user, the run is scored like one of the paper's user tests (simulate does
  // the same over many users).
  eval::Episode episode;
  const bool has_truth = std::any_of(spec.topics.begin(), spec.topics.end(),
                                     [](const auto& t) { return t.type == "TruthEvent"; });
  if (has_truth) cli::AttachEpisode(*exec, spec, opt.clock, &episode);
  for (const auto& t : spec.topics) {
    if (t.type != "GestureEvent") continue;
    exec->Tap(t.name,
              [t0, name = t.name](const graph::MessagePtr& m) {
                const auto* g = m->As<msg::GestureEvent>();
                if (g == nullptr) return;
                const char* arm = g->arm() == msg::Arm::Left    ? " (left arm)"
                                  : g->arm() == msg::Arm::Right ? " (right arm)"
                                                                : "";
                std::printf("  %8.3f s  %s: %s%s, frames %u-%u\n", (g->end_ns() - t0) / 1e9,
                            name.c_str(), msg::EnumNameGestureKind(g->gesture()), arm,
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
  std::unique_ptr<graph::Recorder> recorder;
  std::unique_ptr<graph::Visualization> viz;
  if (visualize) {
#ifdef DEIXIS_HAVE_FOXGLOVE
    viz = std::make_unique<viz::FoxgloveScene>();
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
    if (auto st =
            graph::Recorder::Start(*exec, spec, opt.clock, opt.clock->is_virtual(), record_topics,
                                   record_out, &recorder, viz.get(), spec.record.invocations);
        !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
  }
  Status st;
  {
    StopOnSignal stop(exec.get());
    st = exec->Run();
  }
  if (recorder) {
    if (auto rs = recorder->Finish(); !rs.ok()) {
      std::fprintf(stderr, "deixis: %s\n", rs.message().c_str());
      return 1;
    }
    std::printf("captured %llu messages to %s (invocation logs: %llu bytes)\n",
                static_cast<unsigned long long>(recorder->messages()), recorder->path().c_str(),
                static_cast<unsigned long long>(recorder->invocation_bytes()));
  }
  graph::RunReport r = exec->Report();
  if (has_truth && !episode.truth.empty()) {
    const eval::EpisodeScore sc = eval::ScoreEpisode(episode);
    std::printf("user test (gesture end, or a point's start, to the robot's response):\n");
    for (const auto& g : sc.gestures)
      std::printf("  %-9s %s%s\n", eval::GKindName(g.kind),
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
  std::printf("%s", graph::ReportSummary(r).c_str());
  if (!report.empty() && !WriteJson(report, graph::ReportToJson(r))) return 1;
  if (!st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace deixis::cli
