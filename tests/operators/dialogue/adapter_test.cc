// dialogue through its contract alone: gestures, pointed locations, candidates and the robot's
// progress in, commands, questions and decisions out, its timeouts on the virtual clock.
#include <gtest/gtest.h>

#include "tests/operators/adapter_util.h"

namespace deixis::adapters {
namespace {

// A gesture from `begin` (default: just before) to `t`, its first and last frames' stamps.
MessagePtr Gesture(msg::GestureKind kind, int64_t t, int64_t begin = -1) {
  flatbuffers::FlatBufferBuilder fbb;
  auto hdr = msg::CreateHeader(fbb, 0, t, t);
  return Finish(fbb, msg::CreateGestureEvent(fbb, hdr, kind, msg::Arm::Right, 0, 0,
                                             begin >= 0 ? begin : t - 1, t, 0));
}

MessagePtr Target(float x, float z, int64_t t) {
  flatbuffers::FlatBufferBuilder fbb;
  auto hdr = msg::CreateHeader(fbb, 0, t, t);
  const msg::Vec3 hand(0.3f, 0.1f, 2.2f), dir(0, -0.6f, 0.8f), target(x, -0.75f, z);
  return Finish(fbb, msg::CreatePointingTarget(fbb, hdr, msg::PointingStatus::Ok, msg::Arm::Right,
                                               &hand, &dir, &target, t));
}

// Objects found around the target (tx, -0.75, tz), as the segmenter reports them.
MessagePtr Candidates(std::vector<Eigen::Vector3f> at, int64_t t, float tx, float tz) {
  flatbuffers::FlatBufferBuilder fbb;
  std::vector<flatbuffers::Offset<msg::ObjectCandidate>> cs;
  for (const auto& p : at) {
    const msg::Vec3 c(p.x(), p.y(), p.z()), lo(p.x() - 0.1f, p.y(), p.z() - 0.1f),
        hi(p.x() + 0.1f, p.y() + 0.2f, p.z() + 0.1f);
    cs.push_back(msg::CreateObjectCandidate(fbb, &c, 0.04f, &lo, &hi, 500));
  }
  auto cv = fbb.CreateVector(cs);
  auto hdr = msg::CreateHeader(fbb, 0, t, t);
  const msg::Vec3 target(tx, -0.75f, tz);
  return Finish(fbb, msg::CreateObjectCandidates(fbb, hdr, &target, 0.55f, cv));
}

std::vector<msg::RobotAction> Actions(const OperatorRunner& r) {
  std::vector<msg::RobotAction> a;
  for (const auto& e : r.Outputs("commands"))
    a.push_back(e.message->As<msg::RobotCommand>()->action());
  return a;
}

TEST(DialogueAdapter, AWaveIsWavedBackAndGreeted) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue", &r).ok());
  ASSERT_TRUE(
      r->Feed("gestures", 1'000'000'000, Gesture(msg::GestureKind::Wave, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Run(2'000'000'000).ok());
  const auto a = Actions(*r);
  EXPECT_NE(std::find(a.begin(), a.end(), msg::RobotAction::WaveBack), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), msg::RobotAction::Say), a.end());
  for (const auto& e : r->Outputs("commands")) EXPECT_EQ(e.t_ns, 1'000'000'000);  // at once
  EXPECT_TRUE(r->Outputs("decisions").empty());
}

// The segmenter's objects may come before the target they were searched around (two topics: no
// order between them): the point still finds them, at once.
TEST(DialogueAdapter, ObjectsThatComeBeforeTheirTargetAreUsed) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue", &r).ok());
  ASSERT_TRUE(r->Feed("objects", 1'000'000'000,
                      Candidates({{0.32f, -0.65f, 3.02f}}, 1'000'000'000, 0.3f, 3.0f))
                  .ok());
  ASSERT_TRUE(r->Feed("targets", 1'000'100'000, Target(0.3f, 3.0f, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Run(3'000'000'000).ok());
  ASSERT_EQ(r->Outputs("decisions").size(), 1u);
  const auto* d = r->Outputs("decisions")[0].message->As<msg::Decision>();
  EXPECT_EQ(d->outcome(), msg::DecisionOutcome::Chosen);
  EXPECT_EQ(r->Outputs("decisions")[0].t_ns, 1'000'100'000);
}

TEST(DialogueAdapter, ThePointedObjectIsChosenWhenItIsTheOnlyCandidate) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue", &r).ok());
  ASSERT_TRUE(r->Feed("targets", 1'000'000'000, Target(0.3f, 3.0f, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Feed("objects", 1'200'000'000,
                      Candidates({{0.32f, -0.65f, 3.02f}}, 1'200'000'000, 0.3f, 3.0f))
                  .ok());
  ASSERT_TRUE(r->Run(3'000'000'000).ok());
  ASSERT_EQ(r->Outputs("decisions").size(), 1u);
  const auto* d = r->Outputs("decisions")[0].message->As<msg::Decision>();
  EXPECT_EQ(d->outcome(), msg::DecisionOutcome::Chosen);
  EXPECT_NEAR(d->object()->x(), 0.32f, 1e-4f);
  EXPECT_EQ(r->Outputs("decisions")[0].t_ns, 1'200'000'000);
  const auto a = Actions(*r);
  EXPECT_NE(std::find(a.begin(), a.end(), msg::RobotAction::DriveTo), a.end());
  EXPECT_TRUE(r->Outputs("questions").empty());  // one candidate: nothing to ask
}

TEST(DialogueAdapter, APointAtNothingEndsOnItsOwnTimerAfterTheSearchTimeout) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue\nparams: {search_timeout_s: 2}", &r).ok());
  ASSERT_TRUE(r->Feed("targets", 1'000'000'000, Target(-0.5f, 3.5f, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Run(10'000'000'000).ok());
  ASSERT_EQ(r->Outputs("decisions").size(), 1u);
  EXPECT_EQ(r->Outputs("decisions")[0].message->As<msg::Decision>()->outcome(),
            msg::DecisionOutcome::NoObject);
  EXPECT_EQ(r->Outputs("decisions")[0].t_ns, 3'000'000'000);  // 2 s after the point, not later
}

// A point at (0, 3) at 1 s and two similar objects around it at 1.2 s: a question is put then.
void AskAboutTwo(OperatorRunner* r) {
  ASSERT_TRUE(r->Feed("targets", 1'000'000'000, Target(0.0f, 3.0f, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Feed("objects", 1'200'000'000,
                      Candidates({{0.25f, -0.65f, 3.0f}, {-0.25f, -0.65f, 3.0f}}, 1'200'000'000,
                                 0.0f, 3.0f))
                  .ok());
}

TEST(DialogueAdapter, TwoCandidatesAreAskedAboutAndAYesChoosesTheOneAsked) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue", &r).ok());
  ASSERT_NO_FATAL_FAILURE(AskAboutTwo(r.get()));
  ASSERT_TRUE(
      r->Feed("gestures", 4'000'000'000, Gesture(msg::GestureKind::Nod, 4'000'000'000)).ok());
  ASSERT_TRUE(r->Run(6'000'000'000).ok());
  ASSERT_EQ(r->Outputs("questions").size(), 1u);
  const auto* q = r->Outputs("questions")[0].message->As<msg::Question>();
  ASSERT_EQ(r->Outputs("decisions").size(), 1u);
  const auto* d = r->Outputs("decisions")[0].message->As<msg::Decision>();
  EXPECT_EQ(d->outcome(), msg::DecisionOutcome::Chosen);
  EXPECT_EQ(d->object_index(), static_cast<int>(q->candidate()));
  EXPECT_EQ(r->Outputs("decisions")[0].t_ns, 4'000'000'000);
}

// A nod that began before the question was put (by more than answer_lead_s, 0.5 s) is no answer
// to it: ignored, with a health event; the nod that follows the question answers it.
TEST(DialogueAdapter, ANodBegunBeforeTheQuestionIsNoAnswerToIt) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: dialogue", &r).ok());
  ASSERT_NO_FATAL_FAILURE(AskAboutTwo(r.get()));  // the question is put at 1.2 s
  ASSERT_TRUE(
      r->Feed("gestures", 2'000'000'000, Gesture(msg::GestureKind::Nod, 2'000'000'000, 500'000'000))
          .ok());
  ASSERT_TRUE(r->Feed("gestures", 4'000'000'000,
                      Gesture(msg::GestureKind::Negate, 4'000'000'000, 3'000'000'000))
                  .ok());
  ASSERT_TRUE(r->Run(6'000'000'000).ok());
  ASSERT_EQ(r->Outputs("decisions").size(), 1u);
  EXPECT_EQ(r->Outputs("decisions")[0].t_ns, 4'000'000'000);  // decided by the shake, not the nod
  const auto* q = r->Outputs("questions")[0].message->As<msg::Question>();
  const auto* d = r->Outputs("decisions")[0].message->As<msg::Decision>();
  EXPECT_NE(d->object_index(), static_cast<int>(q->candidate()));  // "no": the other one
  int ignored = 0;
  for (const auto& e : r->HealthEvents()) {
    const auto* h = e.message->As<msg::HealthEvent>();
    if (h->what() &&
        std::string(h->what()->c_str()).find("before the question was put") != std::string::npos)
      ++ignored;
  }
  EXPECT_EQ(ignored, 1);
}

}  // namespace
}  // namespace deixis::adapters
