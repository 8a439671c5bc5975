// The in-process executor: ordering, zero-copy delivery, bounded queues, drops and shutdown.
#include <gtest/gtest.h>

#include <thread>

#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

std::string Pipeline(int count, double period_ms, int queue, const std::string& policy,
                     double sink_work_ms, int burst = 1, int payload = 16) {
  return fmt::format(R"(
operators:
  src:
    type: test_source
    params: {{count: {}, period_ms: {}, burst: {}, payload_bytes: {}}}
    outputs: {{out: frames}}
  sink:
    type: test_sink
    params: {{work_ms: {}}}
    inputs:
      in: {{topic: frames, queue: {}, policy: {}}}
)",
                     count, period_ms, burst, payload, sink_work_ms, queue, policy);
}

class ExecutorModes : public ::testing::TestWithParam<bool> {};

// Delivery per topic is in order, each message once, with consecutive sequence numbers.
TEST_P(ExecutorModes, DeliversEveryMessageOfATopicInOrder) {
  TestRun run(LoadText(Pipeline(200, 0.2, 8, "block", 0)), GetParam());
  graph::RunReport r = run.Run();
  auto seen = run.SeenBy("sink");
  ASSERT_EQ(seen.size(), 200u);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].frame_index, i);
    EXPECT_EQ(seen[i].seq, i);
  }
  EXPECT_EQ(FindTopic(r, "frames")->messages, 200u);
  EXPECT_EQ(FindTopic(r, "frames")->drops, 0u);
  EXPECT_EQ(r.stop_reason, "sources ended");
}

// Zero copy: every subscriber is handed the very buffer the publisher built, by address: the
// bytes each sink got end at the last byte of the source's own builder before Emit (a flatbuffers
// builder writes from the end of its buffer), and the tap sees the same. Comparing the tap with the
// subscribers alone would pass with a copy made at Emit and handed to all of them.
TEST_P(ExecutorModes, HandsEverySubscriberTheBytesThePublisherWrote) {
  const std::string yaml = R"(
operators:
  src:
    type: test_source
    params: {count: 20, period_ms: 1, payload_bytes: 524288}
    outputs: {out: frames}
  a: {type: test_sink, inputs: {in: {topic: frames, policy: block}}}
  b: {type: test_sink, inputs: {in: {topic: frames, policy: block}}}
)";
  TestRun run(LoadText(yaml), GetParam());
  std::vector<const uint8_t*> published;
  ASSERT_TRUE(
      run.exec->Tap("frames", [&](const graph::MessagePtr& m) { published.push_back(m->data()); })
          .ok());
  run.Run();
  auto built = run.SeenBy("src"), a = run.SeenBy("a"), b = run.SeenBy("b");
  ASSERT_EQ(published.size(), 20u);
  ASSERT_EQ(built.size(), 20u);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (size_t i = 0; i < published.size(); ++i) {
    ASSERT_NE(built[i].last, nullptr);
    EXPECT_EQ(a[i].last, built[i].last)
        << "frame " << i << ": sink a got a copy, not the builder's buffer";
    EXPECT_EQ(b[i].last, built[i].last)
        << "frame " << i << ": sink b got a copy, not the builder's buffer";
    EXPECT_EQ(a[i].data, published[i]) << "frame " << i;
    EXPECT_EQ(b[i].data, published[i]) << "frame " << i;
  }
}

// A slow consumer with keep_last and a burst it cannot take: the oldest are dropped and counted.
TEST(ExecutorSingle, KeepLastQueueDropsTheOldestAndCountsEveryDrop) {
  TestRun run(LoadText(Pipeline(40, 10, 3, "keep_last", 0, /*burst=*/10)));
  graph::RunReport r = run.Run();
  auto seen = run.SeenBy("sink");
  // Four bursts of ten into a queue of three: the last three of each burst survive.
  ASSERT_EQ(seen.size(), 12u);
  EXPECT_EQ(seen[0].frame_index, 7u);
  EXPECT_EQ(seen[2].frame_index, 9u);
  EXPECT_EQ(seen[3].frame_index, 17u);
  EXPECT_EQ(FindTopic(r, "frames")->drops, 28u);
  EXPECT_EQ(FindOp(r, "sink")->drops, 28u);
}

// In single mode a block queue never drops: it holds the whole burst.
TEST(ExecutorSingle, BlockQueueNeverDrops) {
  TestRun run(LoadText(Pipeline(40, 10, 3, "block", 0, /*burst=*/10)));
  graph::RunReport r = run.Run();
  EXPECT_EQ(run.SeenBy("sink").size(), 40u);
  EXPECT_EQ(FindTopic(r, "frames")->drops, 0u);
}

// Live: a consumer slower than its producer with keep_last loses messages, and every loss counts.
TEST(ExecutorThreaded, SlowConsumerWithKeepLastDropsAndCounts) {
  TestRun run(LoadText(Pipeline(200, 0.1, 2, "keep_last", 2.0)), /*threaded=*/true);
  graph::RunReport r = run.Run();
  const uint64_t received = run.SeenBy("sink").size();
  const uint64_t drops = FindTopic(r, "frames")->drops;
  EXPECT_GT(drops, 0u);
  EXPECT_EQ(received + drops, 200u);
  auto seen = run.SeenBy("sink");
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_LT(seen[i - 1].frame_index, seen[i].frame_index);
}

// Live: with block, the producer waits for the slow consumer and nothing is lost.
TEST(ExecutorThreaded, SlowConsumerWithBlockLosesNothing) {
  TestRun run(LoadText(Pipeline(60, 0.1, 2, "block", 1.0)), /*threaded=*/true);
  graph::RunReport r = run.Run();
  EXPECT_EQ(run.SeenBy("sink").size(), 60u);
  EXPECT_EQ(FindTopic(r, "frames")->drops, 0u);
}

// Run to completion: a cheap consumer whose worker is idle is run by its producer's worker right
// after the producer's invocation (no futex wake: bench/hop_bench), and in order, each message
// once, nothing dropped. Without it (run_to_completion off) it only ever runs on its own thread.
TEST(ExecutorThreaded, RunsAnIdleCheapConsumerOnItsProducersThreadInOrder) {
  for (bool rtc : {true, false}) {
    SCOPED_TRACE(rtc ? "run to completion" : "woken");
    TestRun run(LoadText(Pipeline(300, 0.3, 8, "block", 0)), /*threaded=*/true, rtc);
    graph::RunReport r = run.Run();
    const auto src = run.SeenBy("src"), sink = run.SeenBy("sink");
    ASSERT_EQ(src.size(), 300u);
    ASSERT_EQ(sink.size(), 300u);
    EXPECT_EQ(FindTopic(r, "frames")->drops, 0u);
    size_t on_producer = 0;
    for (size_t i = 0; i < sink.size(); ++i) {
      EXPECT_EQ(sink[i].frame_index, i);
      if (sink[i].thread == src[i].thread) ++on_producer;
    }
    // The first message goes to the sink's own thread (its cost is not known yet); on a loaded
    // machine the sink's worker may now and then be awake when the next one comes.
    if (rtc)
      EXPECT_GE(on_producer, 240u);
    else
      EXPECT_EQ(on_producer, 0u);
  }
}

// A consumer that feeds a `block` queue keeps its own thread (a taken-over operator must never
// wait on anyone), and a burst that fills a taken-over consumer's queue gives it back to its
// worker: nothing is lost either way.
TEST(ExecutorThreaded, ABurstIntoATakenOverConsumerLosesNothing) {
  TestRun run(LoadText(Pipeline(400, 0.5, 4, "block", 0, /*burst=*/20)), /*threaded=*/true);
  graph::RunReport r = run.Run();
  const auto sink = run.SeenBy("sink");
  ASSERT_EQ(sink.size(), 400u);
  for (size_t i = 0; i < sink.size(); ++i) EXPECT_EQ(sink[i].frame_index, i);
  EXPECT_EQ(FindTopic(r, "frames")->drops, 0u);
}

// A stop request ends a never-ending graph promptly, and every operator is closed.
TEST(ExecutorThreaded, StopsCleanlyOnRequestAndClosesOperators) {
  TestRun run(LoadText(Pipeline(1'000'000'000, 1, 8, "keep_last", 0)), /*threaded=*/true);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    run.exec->RequestStop();
  });
  graph::RunReport r = run.Run();
  stopper.join();
  EXPECT_EQ(r.stop_reason, "stop requested");
  EXPECT_LT(r.wall_time_s, 2.0);
  EXPECT_GT(run.SeenBy("sink").size(), 10u);
  std::lock_guard<std::mutex> lk(TheRecorder().mu);
  EXPECT_TRUE(TheRecorder().closed["sink"]);
}

// The virtual clock jumps from event to event: 100 frames 10 ms apart take ~1 s of clock time
// and no wall time to speak of.
TEST(ExecutorSingle, VirtualClockJumpsBetweenEvents) {
  TestRun run(LoadText(Pipeline(100, 10, 8, "keep_last", 0)));
  graph::RunReport r = run.Run();
  EXPECT_NEAR(r.clock_time_s, 0.99, 1e-6);
  EXPECT_LT(r.wall_time_s, 0.5);
  auto seen = run.SeenBy("sink");
  ASSERT_EQ(seen.size(), 100u);
  EXPECT_EQ(seen[99].at_ns - seen[0].at_ns, 990'000'000);
}

// An operator's error is counted and reported on the health topic; the graph goes on.
TEST(ExecutorSingle, OperatorErrorsBecomeHealthEventsAndTheGraphGoesOn) {
  const std::string yaml = R"(
operators:
  src: {type: test_source, params: {count: 30, period_ms: 1}, outputs: {out: frames}}
  relay:
    type: test_relay
    params: {fail_every: 10}
    inputs: {in: frames}
    outputs: {out: relayed}
  sink: {type: test_sink, inputs: {in: relayed}}
)";
  TestRun run(LoadText(yaml));
  std::vector<std::string> events;
  ASSERT_TRUE(run.exec
                  ->Tap("health.events",
                        [&](const graph::MessagePtr& m) {
                          events.push_back(m->As<msg::HealthEvent>()->what()->str());
                        })
                  .ok());
  graph::RunReport r = run.Run();
  EXPECT_EQ(FindOp(r, "relay")->errors, 3u);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0], "frame 0 rejected");
  EXPECT_EQ(run.SeenBy("sink").size(), 27u);
  EXPECT_EQ(r.health_events, 3u);
}

// The run stops when the profile's duration has passed on the clock.
TEST(ExecutorSingle, DurationLimitStopsTheRun) {
  TestRun run(LoadText(Pipeline(1000, 10, 8, "keep_last", 0) + "executor: {duration_s: 0.5}\n"));
  graph::RunReport r = run.Run();
  EXPECT_EQ(r.stop_reason, "duration");
  EXPECT_EQ(run.SeenBy("sink").size(), 51u);  // t = 0, 10, ..., 500 ms
}

// A graph split over two processes cannot run as one without --process.
TEST(ExecutorCreate, RefusesAProfileSpanningProcessesWithoutProcess) {
  const std::string yaml = Pipeline(10, 1, 8, "keep_last", 0) + R"(
hosts: {h: {address: 127.0.0.1}}
processes: {p1: {host: h}, p2: {host: h}}
placement: {default: p1}
)";
  std::string y = yaml;
  y.replace(y.find("  sink:\n"), 8, "  sink:\n    process: p2\n");
  graph::GraphSpec spec = LoadText(y);
  graph::VirtualClock clock;
  graph::ExecutorOptions opt;
  opt.clock = &clock;
  std::unique_ptr<graph::Executor> exec;
  Status st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("--process"), std::string::npos) << st.message();
  // A process fed by another needs the threaded executor (its inputs come over DDS at any time).
  opt.process = "p2";
  st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("needs the threaded executor"), std::string::npos) << st.message();
}

INSTANTIATE_TEST_SUITE_P(Modes, ExecutorModes, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Threaded" : "Single"; });

}  // namespace
}  // namespace deixis::testing
