// The shipped graph on a real recording, on the virtual clock: the gestures it announces, in
// order, for HuPBA sequence 10 (whose labels are: point_at 292-468, negate 588-655, nod 693-789,
// wave 815-882, 1-based). Derived figures only; the recording is read from ../shared/data.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>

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

namespace deixis::testing {
namespace {

// The main job on the virtual clock: the simulated user of profiles/scenarios/default.yaml waves,
// points at the cookie box among two bottles, is asked "is it the biggest one?", nods; the robot
// shows the cookie box. (The recognisers run with the parameters trained on the real recordings.)
TEST(Pipeline, TheSimulatedUserTestEndsWithTheCookieBoxShown) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");  // the gesture models are rebuilt from it
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(std::string(DEIXIS_SOURCE_DIR) + "/profiles/sim.yaml", graph::Registry::Global(),
                                 &spec, &errors));
  TestRun run(spec);
  std::vector<std::pair<msg::DecisionOutcome, Eigen::Vector3f>> decisions;
  std::vector<msg::RobotAction> actions;
  std::vector<std::string> questions;
  ASSERT_TRUE(run.exec->Tap("dialogue.decisions", [&](const graph::MessagePtr& m) {
                     auto* d = m->As<msg::Decision>();
                     decisions.push_back({d->outcome(), {d->object()->x(), d->object()->y(), d->object()->z()}});
                   }).ok());
  ASSERT_TRUE(run.exec->Tap("robot.commands", [&](const graph::MessagePtr& m) {
                     actions.push_back(m->As<msg::RobotCommand>()->action());
                   }).ok());
  ASSERT_TRUE(run.exec->Tap("dialogue.questions", [&](const graph::MessagePtr& m) {
                     questions.push_back(m->As<msg::Question>()->text()->str());
                   }).ok());
  graph::RunReport r = run.Run();
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_EQ(decisions[0].first, msg::DecisionOutcome::Chosen);
  EXPECT_NEAR(decisions[0].second.x(), 0.35f, 0.06f);  // the cookie box, not a bottle
  EXPECT_NEAR(decisions[0].second.z(), 3.05f, 0.1f);
  ASSERT_EQ(questions.size(), 1u);
  EXPECT_EQ(questions[0], "Is it the biggest one?");
  EXPECT_EQ(actions.front(), msg::RobotAction::WaveBack);
  EXPECT_NE(std::find(actions.begin(), actions.end(), msg::RobotAction::ShowObject), actions.end());
  EXPECT_EQ(r.period_misses, 0u);
}

}  // namespace
}  // namespace deixis::testing
