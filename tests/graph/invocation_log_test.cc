// What each operator saw (graph/invocation_log.h): the log's encoding, and the executor driven by
// a log recorded live (what exact replay rests on).
#include "graph/invocation_log.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

using graph::Invocation;
using graph::InvocationKind;

std::vector<Invocation> RoundTrip(const std::vector<Invocation>& in, size_t ports,
                                  size_t* bytes = nullptr) {
  graph::InvocationEncoder enc(ports);
  for (const auto& i : in) enc.Add(i);
  const std::vector<uint8_t> batch = enc.Take();
  if (bytes) *bytes = batch.size();
  std::vector<Invocation> out;
  Status st = graph::DecodeInvocations(batch.data(), batch.size(), ports, &out);
  EXPECT_TRUE(st.ok()) << st.message();
  return out;
}

TEST(InvocationLog, EveryKindOfEntryComesBackAsItWent) {
  std::mt19937_64 rng(3);
  std::vector<Invocation> in{{InvocationKind::kOpen, -1, 0, 1'000'000'000}};
  std::vector<uint64_t> next(3, 0);
  int64_t now = 1'000'000'000;
  for (int i = 0; i < 5000; ++i) {
    const int what = static_cast<int>(rng() % 5);
    // Time mostly goes on, sometimes by a lot, and the log must not assume it (a run's first
    // invocation, another process's clock): steps back too.
    now += static_cast<int64_t>(rng() % 40'000'000) - (i % 97 == 0 ? 5'000'000'000 : 0);
    if (what == 0) {
      in.push_back({InvocationKind::kTimer, -1, 0, now});
    } else {
      const int port = what % 3;
      next[port] += rng() % 10 == 0 ? 1 + rng() % 50 : 0;  // messages dropped before this one
      in.push_back({InvocationKind::kInput, port, next[port]++, now});
    }
  }
  in.push_back({InvocationKind::kInput, 2, uint64_t{1} << 40, INT64_MIN + 5});
  in.push_back({InvocationKind::kClose, -1, 0, INT64_MAX});
  size_t bytes = 0;
  EXPECT_EQ(RoundTrip(in, 3, &bytes), in);
  // A few bytes an invocation: a tag, a usually-zero index step, a time step of milliseconds.
  EXPECT_LT(bytes, 7 * in.size());
}

TEST(InvocationLog, EachBatchDecodesOnItsOwn) {
  graph::InvocationEncoder enc(1);
  enc.Add({InvocationKind::kInput, 0, 7, 100});
  enc.Add({InvocationKind::kInput, 0, 9, 150});
  const auto first = enc.Take();
  enc.Add({InvocationKind::kInput, 0, 10, 170});
  const auto second = enc.Take();
  std::vector<Invocation> out;
  ASSERT_TRUE(graph::DecodeInvocations(second.data(), second.size(), 1, &out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], (Invocation{InvocationKind::kInput, 0, 10, 170}));
  out.clear();
  ASSERT_TRUE(graph::DecodeInvocations(first.data(), first.size(), 1, &out).ok());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].index, 9u);
}

TEST(InvocationLog, ALogThatDoesNotDecodeIsAnErrorSayingWhere) {
  graph::InvocationEncoder enc(2);
  enc.Add({InvocationKind::kInput, 1, 300, 123'456'789});
  const std::vector<uint8_t> good = enc.Take();
  std::vector<Invocation> out;
  // Cut short anywhere.
  for (size_t n = 1; n < good.size(); ++n) {
    Status st = graph::DecodeInvocations(good.data(), n, 2, &out);
    EXPECT_FALSE(st.ok()) << n;
    EXPECT_NE(st.message().find("cut short"), std::string::npos) << st.message();
  }
  // An input the operator does not have.
  Status st = graph::DecodeInvocations(good.data(), good.size(), 1, &out);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("names input 1, and the operator has 1"), std::string::npos)
      << st.message();
  // A message index below zero (step -1 from 0).
  const std::vector<uint8_t> below{3, 1, 0};
  st = graph::DecodeInvocations(below.data(), below.size(), 1, &out);
  EXPECT_NE(st.message().find("below 0"), std::string::npos) << st.message();
  // The most negative step there is (INT64_MIN, whose negation overflowed: the fuzzer's find).
  const std::vector<uint8_t> most{3, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01, 0};
  st = graph::DecodeInvocations(most.data(), most.size(), 1, &out);
  EXPECT_NE(st.message().find("below 0"), std::string::npos) << st.message();
  // A number longer than 64 bits.
  std::vector<uint8_t> longer(11, 0x80);
  longer.push_back(0);
  st = graph::DecodeInvocations(longer.data(), longer.size(), 1, &out);
  EXPECT_NE(st.message().find("longer than 10 bytes"), std::string::npos) << st.message();
  const std::vector<uint8_t> wide{0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f};
  st = graph::DecodeInvocations(wide.data(), wide.size(), 1, &out);
  EXPECT_NE(st.message().find("does not fit 64 bits"), std::string::npos) << st.message();
}

// Live and threaded, a consumer slower than its producer drops messages; the relay then the sink
// are driven from what they recorded: the relay re-emits exactly the frames it emitted live (the
// drops skipped in the log's indexes), and the sink is handed each at the clock time it had live.
TEST(InvocationLog, AnExecutorDrivenByALiveLogDoesWhatTheLiveRunDid) {
  const std::string yaml = R"(
operators:
  src:
    type: test_source
    params: {count: 150, period_ms: 0.2}
    outputs: {out: frames}
  relay:
    type: test_relay
    params: {work_ms: 1.0}
    inputs: {in: {topic: frames, queue: 2, policy: keep_last}}
    outputs: {out: relayed}
  sink:
    type: test_sink
    inputs: {in: {topic: relayed, queue: 64, policy: block}}
)";
  const graph::GraphSpec spec = LoadText(yaml, "driven.yaml");
  std::map<std::string, std::vector<Invocation>> logs;
  std::map<std::string, std::vector<graph::MessagePtr>> captured;
  std::vector<Seen> live_seen;
  uint64_t drops = 0;
  {
    TestRun run(spec, /*threaded=*/true);
    std::mutex mu;
    for (const char* t : {"frames", "relayed"})
      ASSERT_TRUE(
          run.exec->Tap(t, [&captured, t](const graph::MessagePtr& m) { captured[t].push_back(m); })
              .ok());
    ASSERT_TRUE(run.exec
                    ->LogInvocations(
                        [&](const graph::OperatorSpec& op, std::vector<uint8_t> batch) {
                          std::lock_guard<std::mutex> lk(mu);
                          const size_t ports = op.inputs.size();
                          ASSERT_TRUE(graph::DecodeInvocations(batch.data(), batch.size(), ports,
                                                               &logs[op.name])
                                          .ok());
                        },
                        64)  // small batches: many of them
                    .ok());
    graph::RunReport r = run.Run();
    drops = FindTopic(r, "frames")->drops;
    live_seen = run.SeenBy("sink");
  }
  ASSERT_GT(drops, 0u) << "the live run dropped nothing: this test checks nothing about drops";
  ASSERT_EQ(captured["relayed"].size(), live_seen.size());
  ASSERT_EQ(logs["relay"].front().kind, InvocationKind::kOpen);
  ASSERT_EQ(logs["relay"].back().kind, InvocationKind::kClose);
  EXPECT_EQ(logs["relay"].size(), 2 + captured["relayed"].size());

  graph::VirtualClock clock(0);
  graph::ExecutorOptions opt;
  opt.clock = &clock;
  opt.quiet = true;
  opt.isolated = true;
  std::unique_ptr<graph::Executor> exec;
  ASSERT_TRUE(graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec).ok());
  std::vector<graph::MessagePtr> relayed;
  ASSERT_TRUE(exec->Tap("relayed", [&](const graph::MessagePtr& m) { relayed.push_back(m); }).ok());
  graph::DriveSpec drive;
  drive.logs = logs;
  drive.message = [&](int topic, uint64_t index) -> graph::MessagePtr {
    const auto& v = captured[spec.topics[topic].name];
    return index < v.size() ? v[index] : nullptr;
  };
  TheRecorder().Reset();
  Status st = exec->Drive(drive);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(relayed.size(), captured["relayed"].size());
  for (size_t i = 0; i < relayed.size(); ++i) {
    const auto* a = captured["relayed"][i]->As<msg::DepthFrame>();
    const auto* b = relayed[i]->As<msg::DepthFrame>();
    EXPECT_EQ(a->frame_index(), b->frame_index()) << i;
    EXPECT_EQ(a->header()->seq(), b->header()->seq()) << i;
    EXPECT_EQ(a->header()->stamp_ns(), b->header()->stamp_ns()) << i;
  }
  std::vector<Seen> driven_seen;
  {
    std::lock_guard<std::mutex> lk(TheRecorder().mu);
    driven_seen = TheRecorder().seen["sink"];
  }
  ASSERT_EQ(driven_seen.size(), live_seen.size());
  for (size_t i = 0; i < live_seen.size(); ++i) {
    EXPECT_EQ(driven_seen[i].frame_index, live_seen[i].frame_index) << i;
    EXPECT_EQ(driven_seen[i].at_ns, live_seen[i].at_ns) << "the sink's clock at message " << i;
  }

  // A log that reads a message the capture does not hold stops the drive, naming it.
  drive.message = [](int, uint64_t) -> graph::MessagePtr { return nullptr; };
  std::unique_ptr<graph::Executor> again;
  ASSERT_TRUE(graph::Executor::Create(spec, graph::Registry::Global(), opt, &again).ok());
  st = again->Drive(drive);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("reads message #"), std::string::npos) << st.message();
  // And one without the log of an operator it must drive is refused.
  drive.logs.erase("sink");
  std::unique_ptr<graph::Executor> third;
  ASSERT_TRUE(graph::Executor::Create(spec, graph::Registry::Global(), opt, &third).ok());
  st = third->Drive(drive);
  EXPECT_NE(st.message().find("no invocation log for operator 'sink'"), std::string::npos)
      << st.message();
}

}  // namespace
}  // namespace deixis::testing
