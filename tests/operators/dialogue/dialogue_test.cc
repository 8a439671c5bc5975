// The dialogue on scripted events: every branch of the state machine.
#include <gtest/gtest.h>

#include "operators/dialogue/dialogue_logic.h"

namespace deixis::dialogue {
namespace {

const Eigen::Vector3f kRobot(0, -0.7f, 0);
const Eigen::Vector3f kTarget(0, -0.7f, 3);

Candidate C(float x, float area) { return {{x, -0.6f, 3.0f}, area}; }

Dialogue Searching() {
  Dialogue d({});
  Output o = d.OnPoint(kTarget, kRobot);
  EXPECT_EQ(d.state(), State::kSearching);
  EXPECT_EQ(o.commands.back().kind, Command::Kind::kDriveTo);
  EXPECT_NEAR(o.commands.back().goal.z(), 3.0f - 0.6f, 1e-5);  // stops short of the target
  return d;
}

bool Shows(const Output& o, int candidate, const std::vector<Candidate>& c) {
  return o.decision && o.decision->outcome == Decision::Outcome::kChosen &&
         o.decision->candidate == candidate && !o.commands.empty() &&
         o.commands.back().kind == Command::Kind::kShowObject &&
         o.commands.back().goal.isApprox(c[candidate].centroid);
}

TEST(Dialogue, AWaveIsAnsweredWithAWaveAndAGreeting) {
  Dialogue d({});
  Output o = d.OnWave();
  ASSERT_EQ(o.commands.size(), 2u);
  EXPECT_EQ(o.commands[0].kind, Command::Kind::kWaveBack);
  EXPECT_EQ(o.commands[1].kind, Command::Kind::kSay);
  EXPECT_EQ(d.state(), State::kIdle);
}

TEST(Dialogue, NoCandidateSaysSoAndReturns) {
  Dialogue d = Searching();
  Output o = d.OnCandidates({}, 0);
  ASSERT_TRUE(o.decision);
  EXPECT_EQ(o.decision->outcome, Decision::Outcome::kNoObject);
  EXPECT_EQ(d.state(), State::kIdle);
}

TEST(Dialogue, OneCandidateIsTakenWithoutAQuestion) {
  Dialogue d = Searching();
  std::vector<Candidate> c = {C(0, 0.01f)};
  Output o = d.OnCandidates(c, 0);
  EXPECT_FALSE(o.question);
  EXPECT_TRUE(Shows(o, 0, c));
  EXPECT_EQ(d.state(), State::kDelivering);
  d.OnDelivered();
  EXPECT_EQ(d.state(), State::kIdle);
}

TEST(Dialogue, ClearlyDifferentSizesAskAboutTheBiggest) {
  Dialogue d = Searching();
  std::vector<Candidate> c = {C(-0.2f, 0.004f), C(0.2f, 0.012f)};
  Output o = d.OnCandidates(c, 0);
  ASSERT_TRUE(o.question);
  EXPECT_EQ(o.question->kind, Question::Kind::kBiggest);
  EXPECT_EQ(o.question->candidate, 1);
  EXPECT_TRUE(Shows(d.OnAnswer(true, 1), 1, c));
}

TEST(Dialogue, SimilarSizesAskAboutTheUsersRightAndNoLeavesTheOther) {
  Dialogue d = Searching();
  std::vector<Candidate> c = {C(-0.2f, 0.010f), C(0.2f, 0.011f)};
  Output o = d.OnCandidates(c, 0);
  ASSERT_TRUE(o.question);
  EXPECT_EQ(o.question->kind, Question::Kind::kRelative);
  EXPECT_EQ(o.question->candidate, 1);  // the user's right: larger x
  EXPECT_TRUE(Shows(d.OnAnswer(false, 1), 0, c));
}

// Three candidates: "the biggest?" no, then about the remaining two.
TEST(Dialogue, ThreeCandidatesNarrowDownWithTwoQuestions) {
  Dialogue d = Searching();
  std::vector<Candidate> c = {C(-0.25f, 0.003f), C(0.0f, 0.0032f), C(0.28f, 0.012f)};
  Output o1 = d.OnCandidates(c, 0);
  ASSERT_TRUE(o1.question);
  EXPECT_EQ(o1.question->kind, Question::Kind::kBiggest);
  EXPECT_EQ(o1.question->candidate, 2);
  Output o2 = d.OnAnswer(false, 1);
  ASSERT_TRUE(o2.question);
  EXPECT_EQ(o2.question->kind, Question::Kind::kRelative);
  EXPECT_EQ(o2.question->candidate, 1);  // the rightmost of the two left
  EXPECT_EQ(d.state(), State::kAsking);
  EXPECT_TRUE(Shows(d.OnAnswer(false, 2), 0, c));
}

TEST(Dialogue, ATimeoutRepeatsTheQuestionOnceThenGivesUpPolitely) {
  Params p;
  p.answer_timeout_ns = 1000;
  Dialogue d(p);
  d.OnPoint(kTarget, kRobot);
  d.OnCandidates({C(-0.2f, 0.01f), C(0.2f, 0.01f)}, 0);
  // The robot is still driving: the question is not said yet, so the user's time has not started.
  EXPECT_TRUE(d.OnTime(1000).commands.empty());
  EXPECT_EQ(d.deadline_ns(), 4000);  // unless the robot never reports, at four times the timeout
  d.OnQuestionSpoken(500);
  EXPECT_TRUE(d.OnTime(1499).commands.empty());  // not yet
  Output again = d.OnTime(1500);
  ASSERT_TRUE(again.question);
  EXPECT_EQ(again.question->attempt, 2);
  EXPECT_TRUE(d.OnTime(2000).commands.empty());  // the repeat is not said yet either
  d.OnQuestionSpoken(1500);
  Output gave_up = d.OnTime(2500);
  ASSERT_TRUE(gave_up.decision);
  EXPECT_EQ(gave_up.decision->outcome, Decision::Outcome::kGaveUp);
  EXPECT_EQ(d.state(), State::kIdle);
}

TEST(Dialogue, APointWithoutATargetIsExplainedAndAnswersOutsideAQuestionAreOnlyAcknowledged) {
  Dialogue d({});
  Output o = d.OnPoint(std::nullopt, kRobot);
  ASSERT_EQ(o.commands.size(), 1u);
  EXPECT_EQ(d.state(), State::kIdle);
  Output yes = d.OnAnswer(true, 0);
  ASSERT_EQ(yes.commands.size(), 1u);
  EXPECT_EQ(yes.commands[0].text, "Yes, understood.");
  EXPECT_FALSE(yes.decision);
  EXPECT_EQ(d.OnAnswer(false, 0).commands[0].text, "No, understood.");
  EXPECT_EQ(d.state(), State::kIdle);
  Params quiet;
  quiet.acknowledge_unasked = false;
  Dialogue q(quiet);
  EXPECT_TRUE(q.OnAnswer(true, 0).commands.empty());
  // While searching (the robot drives to the target), a stray nod changes nothing.
  d.OnPoint(kTarget, kRobot);
  EXPECT_TRUE(d.OnAnswer(true, 0).commands.empty());
  EXPECT_EQ(d.state(), State::kSearching);
}

TEST(Dialogue, ASearchThatNeverReturnsCandidatesEndsWithNoObject) {
  Params p;
  p.search_timeout_ns = 1000;
  Dialogue d(p);
  d.OnPoint(kTarget, kRobot, 100);
  EXPECT_EQ(d.deadline_ns(), 1100);
  EXPECT_TRUE(d.OnTime(1099).commands.empty());
  Output o = d.OnTime(1100);
  ASSERT_TRUE(o.decision);
  EXPECT_EQ(o.decision->outcome, Decision::Outcome::kNoObject);
  EXPECT_EQ(d.state(), State::kIdle);
  EXPECT_FALSE(d.OnPoint(kTarget, kRobot, 2000).commands.empty());  // a new point is heard again
}

// The candidates and the target come on two topics that nothing orders (other processes, other
// hosts, or the segmenter run inline by the operator that published the target): candidates
// that come first are kept and used by the point at their target, which then needs no timeout.
// Before this, the search waited out its timeout: "Sorry, I cannot see anything there."
TEST(Dialogue, CandidatesThatComeBeforeTheirTargetAreUsedByIt) {
  Params p;
  p.search_timeout_ns = 1000;
  Dialogue d(p);
  std::vector<Candidate> c = {C(0, 0.01f)};
  EXPECT_TRUE(d.OnCandidates(c, 100, kTarget).commands.empty());
  EXPECT_EQ(d.state(), State::kIdle);
  Output o = d.OnPoint(kTarget, kRobot, 150);
  EXPECT_EQ(o.commands.front().text, "Let me see.");
  EXPECT_TRUE(Shows(o, 0, c));
  EXPECT_EQ(d.state(), State::kDelivering);
}

TEST(Dialogue, EarlyCandidatesOfAnotherTargetOrTooOldAreNotUsed) {
  Params p;
  p.search_timeout_ns = 1000;
  const Eigen::Vector3f elsewhere = kTarget + Eigen::Vector3f(0.5f, 0, 0);
  std::vector<Candidate> c = {C(0, 0.01f)};
  {
    Dialogue d(p);
    d.OnCandidates(c, 100, elsewhere);
    EXPECT_FALSE(d.OnPoint(kTarget, kRobot, 150).decision);
    EXPECT_EQ(d.state(), State::kSearching);
    // ... nor do candidates for another target end the search under way.
    EXPECT_FALSE(d.OnCandidates(c, 200, elsewhere).decision);
    EXPECT_EQ(d.state(), State::kSearching);
    EXPECT_TRUE(d.OnCandidates(c, 300, kTarget).decision);
  }
  {
    Dialogue d(p);
    d.OnCandidates(c, 100, kTarget);
    EXPECT_FALSE(d.OnPoint(kTarget, kRobot, 1101 + 100).decision);  // older than the timeout
    EXPECT_EQ(d.state(), State::kSearching);
  }
  {
    Dialogue d(p);
    d.OnCandidates(c, 100, kTarget);
    d.OnSensorRestart();  // the new stream's point is not the old stream's
    EXPECT_FALSE(d.OnPoint(kTarget, kRobot, 150).decision);
  }
}

// A restarted sensor side ends a question or a search (a yes from the new stream must not answer
// the old question); a delivery under way, and an idle robot, are left as they are.
TEST(Dialogue, ASensorRestartGivesUpTheQuestionOrSearchUnderWayAndNothingElse) {
  Dialogue d = Searching();
  const std::vector<Candidate> c{C(-0.3f, 0.02f), C(0.3f, 0.021f)};
  d.OnCandidates(c, 0);
  ASSERT_EQ(d.state(), State::kAsking);
  Output o = d.OnSensorRestart();
  EXPECT_EQ(d.state(), State::kIdle);
  ASSERT_TRUE(o.decision);
  EXPECT_EQ(o.decision->outcome, Decision::Outcome::kGaveUp);
  ASSERT_EQ(o.commands.size(), 1u);
  EXPECT_EQ(o.commands[0].kind, Command::Kind::kSay);
  EXPECT_NE(o.commands[0].text.find("lost sight"), std::string::npos);
  // The new stream's nod is no answer to the old question: only acknowledged.
  Output yes = d.OnAnswer(true, 1);
  EXPECT_FALSE(yes.decision);
  EXPECT_EQ(d.state(), State::kIdle);

  Dialogue s = Searching();
  o = s.OnSensorRestart();
  EXPECT_EQ(s.state(), State::kIdle);
  EXPECT_TRUE(o.decision);

  Dialogue idle({});
  EXPECT_FALSE(idle.OnSensorRestart().decision);
  EXPECT_TRUE(idle.OnSensorRestart().commands.empty());

  Dialogue delivering = Searching();
  delivering.OnCandidates({C(0, 0.02f)}, 0);
  ASSERT_EQ(delivering.state(), State::kDelivering);
  o = delivering.OnSensorRestart();
  EXPECT_EQ(delivering.state(), State::kDelivering);
  EXPECT_FALSE(o.decision);
  EXPECT_TRUE(o.commands.empty());
}

TEST(Dialogue, AQuestionSaysWhereItsCandidateIs) {
  Dialogue d({});
  d.OnPoint(kTarget, kRobot);
  Output o = d.OnCandidates({C(-0.2f, 0.01f), C(0.2f, 0.01f)}, 0);
  ASSERT_TRUE(o.question);
  EXPECT_FLOAT_EQ(o.question->about.x(), 0.2f);  // the one on the user's right: sensor's +x
}

}  // namespace
}  // namespace deixis::dialogue
