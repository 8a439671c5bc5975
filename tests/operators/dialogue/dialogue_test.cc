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

// An answer is to the question put before it: a nod or shake that began before the question (less
// answer_lead_ns, 0.5 s) answers something else. A person who looks down at the object and back
// while pointing makes a nod of sorts; the tail of a shake that answered "the biggest?" no must
// not answer the next question too; the repeat of a question is the same question.
TEST(Dialogue, AnAnswerBegunBeforeItsQuestionWasPutIsIgnored) {
  constexpr int64_t kS = 1'000'000'000;
  Dialogue d = Searching();
  std::vector<Candidate> c = {C(-0.25f, 0.003f), C(0.0f, 0.0032f), C(0.28f, 0.012f)};
  ASSERT_TRUE(d.OnCandidates(c, 10 * kS).question);  // "the biggest?" put at 10 s
  Output o = d.OnAnswer(true, 11 * kS, 8 * kS);      // a nod from 8 s: before the question
  EXPECT_TRUE(o.ignored);
  EXPECT_FALSE(o.decision);
  EXPECT_TRUE(o.commands.empty());
  EXPECT_EQ(d.state(), State::kAsking);
  // A shake from 9.8 s, within the lead: the answer, and the next question is put at 12 s.
  Output next = d.OnAnswer(false, 12 * kS, 9'800'000'000);
  ASSERT_TRUE(next.question);
  EXPECT_FALSE(next.ignored);
  // The same shake going on, reported again from 9.8 s: not an answer to the new question.
  EXPECT_TRUE(d.OnAnswer(false, 12'500'000'000, 9'800'000'000).ignored);
  EXPECT_EQ(d.state(), State::kAsking);
  // Spoken by 12 s and unanswered, it is repeated at 20 s: a nod begun at 15 s answers it.
  d.OnQuestionSpoken(12 * kS);
  Output again = d.OnTime(21 * kS);
  ASSERT_TRUE(again.question);
  EXPECT_EQ(again.question->attempt, 2);
  Output yes = d.OnAnswer(true, 22 * kS, 15 * kS);
  EXPECT_TRUE(Shows(yes, again.question->candidate, c));
  EXPECT_FALSE(yes.ignored);
}

// Where nobody says when the answer began (a spoken answer, a capture from before begin_ns, or
// the test off), every answer counts, as before.
TEST(Dialogue, AnAnswerOfUnknownBeginOrWithTheTestOffCounts) {
  constexpr int64_t kS = 1'000'000'000;
  {
    Dialogue d = Searching();
    std::vector<Candidate> c = {C(-0.2f, 0.004f), C(0.2f, 0.012f)};
    ASSERT_TRUE(d.OnCandidates(c, 10 * kS).question);
    EXPECT_TRUE(Shows(d.OnAnswer(true, 11 * kS), 1, c));
  }
  Params p;
  p.answer_lead_ns = -1;
  Dialogue d(p);
  d.OnPoint(kTarget, kRobot);
  std::vector<Candidate> c = {C(-0.2f, 0.004f), C(0.2f, 0.012f)};
  ASSERT_TRUE(d.OnCandidates(c, 10 * kS).question);
  EXPECT_TRUE(Shows(d.OnAnswer(true, 11 * kS, 1 * kS), 1, c));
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

// ---- engaged: a point nobody announced is confirmed first ----

constexpr int64_t kS = 1'000'000'000;

Params Engaged() {
  Params p;
  p.engaged_ns = 30 * kS;
  return p;
}

bool Drives(const Output& o) {
  for (const auto& c : o.commands)
    if (c.kind == Command::Kind::kDriveTo) return true;
  return false;
}

TEST(Dialogue, APointSoonAfterAWaveIsActedOnAtOnceALaterOneIsConfirmedFirst) {
  Dialogue d(Engaged());
  d.OnWave(100 * kS);
  Output o = d.OnPoint(kTarget, kRobot, 129 * kS);
  EXPECT_TRUE(Drives(o));
  EXPECT_EQ(d.state(), State::kSearching);

  Dialogue late(Engaged());
  late.OnWave(100 * kS);
  o = late.OnPoint(kTarget, kRobot, 131 * kS);
  EXPECT_FALSE(Drives(o));
  ASSERT_TRUE(o.question);
  EXPECT_EQ(o.question->kind, Question::Kind::kConfirm);
  EXPECT_EQ(o.question->candidate, -1);
  EXPECT_TRUE(o.question->about.isApprox(kTarget));
  EXPECT_EQ(late.state(), State::kAsking);
  ASSERT_FALSE(o.commands.empty());
  EXPECT_EQ(o.commands.back().text, "Shall I look over there?");

  Dialogue never(Engaged());  // no wave at all
  EXPECT_TRUE(never.OnPoint(kTarget, kRobot, 5 * kS).question);

  Dialogue paper({});  // engaged_ns 0: the paper's robot drives off at any point
  EXPECT_TRUE(Drives(paper.OnPoint(kTarget, kRobot, 5 * kS)));
}

TEST(Dialogue, AYesToLookThereSearchesWithTheCandidatesSeenMeanwhile) {
  Dialogue d(Engaged());
  d.OnPoint(kTarget, kRobot, 5 * kS);
  // The segmenter looked while the robot asked; the answer took longer than a search's timeout.
  EXPECT_FALSE(d.OnCandidates({C(0, 0.01f)}, 6 * kS, kTarget).decision);
  d.OnQuestionSpoken(7 * kS);
  Output o = d.OnAnswer(true, 20 * kS);
  EXPECT_TRUE(Drives(o));
  std::vector<Candidate> c = {C(0, 0.01f)};
  EXPECT_TRUE(Shows(o, 0, c));
  EXPECT_EQ(d.state(), State::kDelivering);
  // The exchange over, the person is engaged: the next point is acted on at once.
  d.OnDelivered(40 * kS);
  EXPECT_TRUE(Drives(d.OnPoint(kTarget, kRobot, 60 * kS)));
}

TEST(Dialogue, ANoOrNoAnswerToLookThereGoesBackToIdleWithoutADecision) {
  Dialogue no(Engaged());
  no.OnPoint(kTarget, kRobot, 5 * kS);
  Output o = no.OnAnswer(false, 8 * kS);
  EXPECT_FALSE(Drives(o));
  EXPECT_FALSE(o.decision);
  EXPECT_EQ(no.state(), State::kIdle);
  ASSERT_EQ(o.commands.size(), 1u);
  EXPECT_EQ(o.commands[0].text, "All right.");

  Dialogue silent(Engaged());
  silent.OnPoint(kTarget, kRobot, 5 * kS);
  silent.OnQuestionSpoken(6 * kS);
  o = silent.OnTime(6 * kS + Params{}.answer_timeout_ns);
  ASSERT_TRUE(o.question);  // asked once more
  EXPECT_EQ(o.question->kind, Question::Kind::kConfirm);
  EXPECT_EQ(o.question->attempt, 2);
  silent.OnQuestionSpoken(15 * kS);
  o = silent.OnTime(15 * kS + Params{}.answer_timeout_ns);
  EXPECT_FALSE(o.decision);
  EXPECT_TRUE(o.commands.empty());
  EXPECT_EQ(silent.state(), State::kIdle);

  // A point without a floor target while nobody is engaged says nothing either.
  Dialogue quiet(Engaged());
  EXPECT_TRUE(quiet.OnPoint(std::nullopt, kRobot, 5 * kS).commands.empty());
  EXPECT_EQ(quiet.state(), State::kIdle);
}

TEST(Dialogue, AnEndedExchangeEngagesASensorRestartDoesNot) {
  Dialogue d(Engaged());
  d.OnWave(0);
  d.OnPoint(kTarget, kRobot, 10 * kS);
  d.OnCandidates({}, 12 * kS);  // nothing there: the exchange ends at 12 s
  EXPECT_EQ(d.state(), State::kIdle);
  EXPECT_TRUE(Drives(d.OnPoint(kTarget, kRobot, 41 * kS)));  // 29 s after it

  Dialogue r(Engaged());
  r.OnWave(0);
  r.OnSensorRestart();
  EXPECT_FALSE(Drives(r.OnPoint(kTarget, kRobot, 1 * kS)));
  // A restart while confirming is no given-up exchange.
  Output o = r.OnSensorRestart();
  EXPECT_FALSE(o.decision);
  EXPECT_EQ(r.state(), State::kIdle);
}

}  // namespace
}  // namespace deixis::dialogue
