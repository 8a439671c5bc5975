// The shipped graph on a real recording, on the virtual clock: the gestures it announces, in
// order, for HuPBA sequence 10 (whose labels are: point_at 292-468, negate 588-655, nod 693-789,
// wave 815-882, 1-based). Derived figures only; the recording is read from ../shared/data.
#include <gtest/gtest.h>

#include "tests/graph/test_util.h"
#include "tests/operators/data_dir.h"

namespace deixis::testing {
namespace {

TEST(Pipeline, RecordingProfileAnnouncesTheGesturesOfHupbaSequence10InOrder) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(std::string(DEIXIS_SOURCE_DIR) + "/profiles/recording.yaml",
                                 graph::Registry::Global(), &spec, &errors));
  TestRun run(spec);
  struct Ev {
    msg::GestureKind kind;
    uint32_t begin, end;
  };
  std::vector<Ev> events;
  ASSERT_TRUE(run.exec->Tap("gestures", [&](const graph::MessagePtr& m) {
                     auto* g = m->As<msg::GestureEvent>();
                     events.push_back({g->gesture(), g->begin_frame(), g->end_frame()});
                   }).ok());
  graph::RunReport r = run.Run();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, msg::GestureKind::Negate);
  EXPECT_EQ(events[1].kind, msg::GestureKind::Nod);
  EXPECT_EQ(events[2].kind, msg::GestureKind::Wave);
  // Each is announced (its `end` is the frame it was recognised at) before its labelled interval
  // is over and not more than 2 s (60 frames) before it begins: the head shake here starts about
  // 45 frames before its annotated start (0-based labels).
  const std::pair<uint32_t, uint32_t> labels[3] = {{587, 654}, {692, 788}, {814, 881}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(events[k].end, labels[k].second) << k;
    EXPECT_GE(events[k].end + 60, labels[k].first) << k;
  }
  EXPECT_EQ(r.period_misses + r.budget_misses, 0u);
  EXPECT_EQ(FindTopic(r, "body")->messages, 1036u);
}

}  // namespace
}  // namespace deixis::testing
