// Each kind of deadline, driven past on a virtual clock: the miss is published on
// health.deadlines with its figures and counted in the run report.
#include <gtest/gtest.h>

#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

struct Miss {
  msg::DeadlineKind kind;
  std::string name, topic;
  int64_t expected_ns, actual_ns;
  uint64_t count;
};

std::vector<Miss>* TapMisses(TestRun& run) {
  auto* misses = new std::vector<Miss>();
  EXPECT_TRUE(run.exec
                  ->Tap("health.deadlines",
                        [misses](const graph::MessagePtr& m) {
                          const auto* d = m->As<msg::DeadlineMiss>();
                          misses->push_back({d->kind(), d->name()->str(), d->topic()->str(),
                                             d->expected_ns(), d->actual_ns(), d->count()});
                        })
                  .ok());
  return misses;
}

// Period: the input expects a frame every 50 ms; the source falls silent after 10 frames
// (t = 0..270 ms, 30 ms apart) but runs on to t = 990 ms.
TEST(Deadlines, PeriodMissOncePerPeriodOfSilence) {
  const std::string yaml = R"(
operators:
  src:
    type: test_source
    params: {count: 34, period_ms: 30, silent_after: 10}
    outputs: {out: frames}
  sink:
    type: test_sink
    inputs: {in: {topic: frames, period_ms: 50}}
)";
  TestRun run(LoadText(yaml));
  std::unique_ptr<std::vector<Miss>> misses(TapMisses(run));
  graph::RunReport r = run.Run();
  // Last frame at 270 ms; silence is reported at 320, 370, ..., 970 ms: 14 misses.
  ASSERT_EQ(misses->size(), 14u);
  const Miss& first = misses->front();
  EXPECT_EQ(first.kind, msg::DeadlineKind::Period);
  EXPECT_EQ(first.name, "sink.in");
  EXPECT_EQ(first.topic, "frames");
  EXPECT_EQ(first.expected_ns, 50'000'000);
  EXPECT_EQ(first.actual_ns, 50'000'001);  // strictly longer than the period
  EXPECT_EQ(misses->back().count, 14u);
  EXPECT_EQ(misses->back().actual_ns, 700'000'001);
  EXPECT_EQ(r.period_misses, 14u);
  EXPECT_EQ(r.budget_misses + r.end_to_end_misses, 0u);
}

// A steady 30 ms stream against a 50 ms period never misses.
TEST(Deadlines, NoPeriodMissWhileFramesKeepComing) {
  const std::string yaml = R"(
operators:
  src: {type: test_source, params: {count: 100, period_ms: 30}, outputs: {out: frames}}
  sink: {type: test_sink, inputs: {in: {topic: frames, period_ms: 50}}}
)";
  TestRun run(LoadText(yaml));
  EXPECT_EQ(run.Run().period_misses, 0u);
}

// Budget: every fifth message takes 20 ms against a 10 ms budget.
TEST(Deadlines, BudgetMissWhenHandlingOverruns) {
  const std::string yaml = R"(
operators:
  src: {type: test_source, params: {count: 50, period_ms: 100}, outputs: {out: frames}}
  relay:
    type: test_relay
    params: {work_ms: 20, work_every: 5}
    inputs: {in: frames}
    outputs: {out: relayed}
    budget_ms: 10
  sink: {type: test_sink, inputs: {in: relayed}}
)";
  TestRun run(LoadText(yaml));
  std::unique_ptr<std::vector<Miss>> misses(TapMisses(run));
  graph::RunReport r = run.Run();
  ASSERT_EQ(misses->size(), 10u);
  EXPECT_EQ(misses->front().kind, msg::DeadlineKind::Budget);
  EXPECT_EQ(misses->front().name, "relay");
  EXPECT_EQ(misses->front().expected_ns, 10'000'000);
  EXPECT_EQ(misses->front().actual_ns, 20'000'000);
  EXPECT_EQ(r.budget_misses, 10u);
}

std::string GestureGraph(double work_ms, double budget_ms, int answers = 1) {
  return fmt::format(R"(
operators:
  gestures: {{type: test_gestures, params: {{count: 4, period_ms: 500}}, outputs: {{gestures: gestures}}}}
  dialogue:
    type: test_responder
    params: {{work_ms: {}, answers: {}}}
    inputs: {{gestures: gestures}}
    outputs: {{commands: robot.commands}}
deadlines:
  end_to_end:
    - {{name: gesture_to_response, from: gestures, to: robot.commands, budget_ms: {}}}
)",
                     work_ms, answers, budget_ms);
}

// End to end: a gesture's end (its stamp) to the first robot command it causes, found through the
// header trace; 30 ms of work against a 20 ms budget misses every time.
TEST(Deadlines, EndToEndMissWhenTheResponseIsLate) {
  TestRun run(LoadText(GestureGraph(30, 20)));
  std::unique_ptr<std::vector<Miss>> misses(TapMisses(run));
  graph::RunReport r = run.Run();
  ASSERT_EQ(misses->size(), 4u);
  EXPECT_EQ(misses->front().kind, msg::DeadlineKind::EndToEnd);
  EXPECT_EQ(misses->front().name, "gesture_to_response");
  EXPECT_EQ(misses->front().topic, "robot.commands");
  EXPECT_EQ(misses->front().expected_ns, 20'000'000);
  EXPECT_EQ(misses->front().actual_ns, 30'000'000);
  ASSERT_EQ(r.end_to_end.size(), 1u);
  EXPECT_EQ(r.end_to_end[0].count, 4u);
  EXPECT_EQ(r.end_to_end[0].misses, 4u);
  EXPECT_EQ(r.end_to_end_misses, 4u);
}

// Only the first command a gesture causes is measured; in time, nothing is missed.
TEST(Deadlines, EndToEndMeasuresTheFirstResponseOnly) {
  TestRun run(LoadText(GestureGraph(10, 20, /*answers=*/3)));
  std::unique_ptr<std::vector<Miss>> misses(TapMisses(run));
  graph::RunReport r = run.Run();
  EXPECT_TRUE(misses->empty());
  ASSERT_EQ(r.end_to_end.size(), 1u);
  EXPECT_EQ(r.end_to_end[0].count, 4u);
  EXPECT_NEAR(r.end_to_end[0].p50_ns, 10'000'000, 200'000);
  EXPECT_EQ(r.end_to_end[0].max_ns, 10'000'000);
  EXPECT_EQ(r.end_to_end[0].unanswered, 0u);
}

}  // namespace
}  // namespace deixis::testing
