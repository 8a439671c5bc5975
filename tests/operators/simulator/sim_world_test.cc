// The simulated world around the recognisers: the user's reactions to the robot (sim_user.h),
// the person in the depth image (sim_render.h), scenario files, the population of users, and the
// scoring of one user test (deploy/evaluation/episode.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "deploy/evaluation/episode.h"
#include "operators/simulator/scenario.h"
#include "operators/simulator/sim_render.h"
#include "operators/simulator/sim_user.h"
#include "operators/simulator/synthetic_scene.h"

namespace deixis::sim {
namespace {

const std::vector<Eigen::Vector3f> kObjects = {
    {-0.25f, -0.7f, 3.0f}, {0.05f, -0.7f, 3.2f}, {0.35f, -0.7f, 3.05f}};

SimUser User(AnswerBy by, int meant, std::vector<Gesture> after = {}) {
  UserParams p;
  p.answers = by;
  SimUser u(p, kObjects, std::move(after), 8.0, 1);
  u.SetMeant(meant);
  return u;
}

TEST(SimUser, AnswersOnlyOnceTheRobotHasFinishedAskingAndTruthfully) {
  SimUser u = User(AnswerBy::kGesture, 2);
  u.OnCommand(7, true, "Is it the biggest one?", 6.0);  // queued behind the drive
  u.OnQuestion(1, {0.34f, -0.6f, 3.0f}, "Is it the biggest one?", 6.0);
  EXPECT_TRUE(u.Due(20.0).empty());  // not heard yet
  u.OnCommandFinished(7, 20.0);
  auto r = u.Due(30.0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].yes);  // the candidate nearest the box is the box
  EXPECT_EQ(r[0].gesture.action, Action::kNod);
  EXPECT_EQ(r[0].answer_to, 1u);
  EXPECT_GT(r[0].at_s, 20.0);  // a human reaction time after the question
  EXPECT_LT(r[0].at_s, 22.0);
}

TEST(SimUser, SaysNoToAnotherObjectAndCanAnswerByVoice) {
  SimUser u = User(AnswerBy::kVoice, 0);
  // The question may arrive after its Say was issued: matched by text (a repeat has a prefix).
  u.OnCommand(3, true, "Sorry, once more: Is it the one on your right?", 1.0);
  u.OnQuestion(2, {0.36f, -0.6f, 3.1f}, "Is it the one on your right?", 1.0);
  u.OnCommandFinished(3, 3.0);
  auto r = u.Due(10.0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].yes);
  EXPECT_EQ(r[0].kind, Reaction::Kind::kVoice);
}

TEST(SimUser, GoesOnWithTheScreenplayWhenTheRobotIsDone) {
  Gesture nod{Action::kNod, 1.5};
  SimUser u = User(AnswerBy::kGesture, 1, {nod});
  u.OnCommand(10, false, "", 12.0);  // ShowObject
  u.OnDecision(12.0);
  EXPECT_TRUE(u.Due(14.0).empty());  // the robot is still showing it
  EXPECT_FALSE(u.QuietAfter());
  u.OnCommandFinished(10, 15.0);
  auto r = u.Due(16.6);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_DOUBLE_EQ(r[0].gesture.start_s, 16.5);
  ASSERT_TRUE(u.QuietAfter());
}

TEST(SimUser, GoesOnAfterAWhileWhenTheRobotNeverFinishesTheTask) {
  SimUser u = User(AnswerBy::kGesture, 1, {Gesture{Action::kShake, 0.5}});
  u.OnCommand(1, true, "Sorry, I could not tell where you are pointing.", 9.0);
  u.OnCommandFinished(1, 11.0);
  EXPECT_TRUE(u.Due(18.0).empty());  // still within the user's patience (8 s of stillness)
  auto r = u.Due(19.5);
  ASSERT_EQ(r.size(), 0u);            // released half a second after giving up waiting...
  EXPECT_EQ(u.Due(20.1).size(), 1u);  // ...here
}

TEST(SimRender, ThePersonStandsInTheDepthImageInFrontOfWhatIsBehind) {
  const seg::Intrinsics k{365, 365, 256, 212};
  Scenario s;
  s.objects = {{"box", -1.0f, 3.5f}};
  std::vector<uint16_t> depth = seg::RenderBoxes(512, 424, k, 0.7f, s.Boxes());
  const std::vector<uint16_t> before = depth;
  BodySim body(Person{1.72f, {-1.0f, -0.7f, 2.4f}}, {}, 1);
  body.At(0);
  const int covered = RenderBody(body.true_joints(), 1.72f, k, 512, 424, &depth);
  EXPECT_GT(covered, 5000);  // a person at 2.4 m covers thousands of pixels
  EXPECT_LT(covered, 40000);
  // The middle of the trunk: nearer than the box behind it, at the person's depth less the trunk.
  const Eigen::Vector3f mid = body.true_joints()[kinect::Joint::kSpineMid];
  const int u = static_cast<int>(k.cx + k.fx * mid.x() / mid.z()),
            v = static_cast<int>(k.cy - k.fy * mid.y() / mid.z());
  const size_t i = static_cast<size_t>(v) * 512 + u;
  EXPECT_NEAR(depth[i] * 0.001, 2.4 - 0.075 * 1.72, 0.04);
  EXPECT_TRUE(before[i] == 0 || before[i] > depth[i]);
  // Far from the person nothing changed.
  EXPECT_EQ(depth[400 * 512 + 500], before[400 * 512 + 500]);
}

std::string Write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(Scenario, ReadsTheUserAndTheStepsAfterTheTask) {
  Scenario s;
  Status st = ReadScenario(std::string(DEIXIS_SOURCE_DIR) + "/profiles/scenarios/default.yaml", &s);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.meant_object, 2);
  EXPECT_EQ(s.screenplay.size(), 2u);
  EXPECT_EQ(s.after_done.size(), 2u);
  EXPECT_EQ(s.user.answers, AnswerBy::kGesture);
}

TEST(Scenario, AMalformedFileNamesItsLine) {
  Scenario s;
  Status st = ReadScenario(Write("s1.yaml",
                                 "objects:\n  - {kind: box, x: 0, z: 3}\nscreenplay:\n  - {at_s: "
                                 "1, after_done_s: 2, do: nod}\n"),
                           &s);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find(":4: give a step either"), std::string::npos) << st.message();
  st = ReadScenario(Write("s2.yaml", "user: {answers: telepathy}\n"), &s);
  EXPECT_NE(st.message().find(":1: `answers: telepathy`"), std::string::npos) << st.message();
  st = ReadScenario(Write("s3.yaml", "user: {style: {wave_hz: -1}}\n"), &s);
  EXPECT_NE(st.message().find("must be positive"), std::string::npos) << st.message();
}

// NaN, infinities and absurd numbers were taken as they were (a person .nan m tall, an object at
// 1e30 m): each is a FILE:LINE error now.
TEST(Scenario, NumbersOutsideWhatARoomCanBeAreErrors) {
  const std::string ok =
      "objects:\n  - {kind: box, x: 0, z: 3}\nscreenplay:\n  - {at_s: 1, do: wave}\n";
  Scenario s;
  ASSERT_TRUE(
      ReadScenario(Write("n0.yaml", "person: {height_m: 1.7, x: 0, z: 2}\n" + ok), &s).ok());
  const std::pair<std::string, std::string> bad[] = {
      {"person: {height_m: .nan}\n" + ok, ":1: person height_m .nan is not in"},
      {"person: {x: .inf}\n" + ok, ":1: person x .inf is not in"},
      {"sensor_height_m: -1\n" + ok, ":1: sensor_height_m -1 is not in"},
      {"objects:\n  - {kind: box, x: 1e30, z: 3}\n", ":2: object x 1e30 is not in"},
      {"user: {reaction_s: .nan}\n", ":1: reaction_s .nan is not in"},
      {"user: {aim_deg: {elevation: 400}}\n", ":1: aim elevation 400 is not in"},
      {"user: {style: {nod_s: .inf}}\n", "must be positive"},
      {"user: {style: {wave_outward_first: 0.5}}\n", ":1: wave_outward_first is 1"},
      {"objects:\n  - {kind: box, x: 0, z: 3}\nscreenplay:\n  - {at_s: .nan, do: wave}\n",
       ":4: at_s .nan is not in"},
  };
  int k = 0;
  for (const auto& [text, want] : bad) {
    const Status st = ReadScenario(Write("n" + std::to_string(++k) + ".yaml", text), &s);
    EXPECT_FALSE(st.ok()) << text;
    EXPECT_NE(st.message().find(want), std::string::npos) << st.message();
  }
}

TEST(Population, ABrokenPopulationFileIsAClearError) {
  Population pop;
  Status st = ReadPopulation(Write("p0.yaml", "wave_s: {mean: 3, sd: 1}\n"), &pop);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("`wave_hz: {mean, sd}` missing"), std::string::npos) << st.message();
  std::string all;
  for (const char* k :
       {"wave_s", "wave_hz", "wave_half_swings", "bent_swing_rad", "straight_swing_rad",
        "straight_centre_rad", "nod_s", "nod_hz", "nod_face_deg", "shake_s", "shake_hz",
        "shake_face_deg", "point_hold_s", "point_elbow_rad", "point_hand_hip_m", "bent_hand_m",
        "bent_rise", "nod_half_swings", "shake_half_swings"})
    all += std::string(k) + ": {mean: 1, sd: 0.1}\n";
  st = ReadPopulation(Write("p1.yaml", all), &pop);
  EXPECT_NE(st.message().find("`straight_arm_share: SHARE` missing"), std::string::npos)
      << st.message();
  const std::string outward = "bent_outward_first_share: 0.3\nstraight_outward_first_share: 0.8\n";
  st = ReadPopulation(
      Write("p2.yaml", all + "straight_arm_share: 0.7\ntwo_handed_share: 0.6\n" + outward), &pop);
  EXPECT_NE(st.message().find("add up to at most 1"), std::string::npos) << st.message();
  st = ReadPopulation(Write("p2b.yaml", all + "straight_arm_share: 0.2\ntwo_handed_share: 0.3\n"),
                      &pop);
  EXPECT_NE(st.message().find("`bent_outward_first_share: SHARE` missing"), std::string::npos)
      << st.message();
  st = ReadPopulation(Write("p2c.yaml", all + "straight_arm_share: 0.2\ntwo_handed_share: 0.3\n"
                                              "bent_outward_first_share: 1.5\n"
                                              "straight_outward_first_share: 0.8\n"),
                      &pop);
  EXPECT_NE(st.message().find("outward-first shares must be in [0, 1]"), std::string::npos)
      << st.message();
  st = ReadPopulation(Write("p3.yaml", "[1, 2"), &pop);
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(
      ReadPopulation(
          Write("p4.yaml", all + "straight_arm_share: 0.2\ntwo_handed_share: 0.3\n" + outward),
          &pop)
          .ok());
  EXPECT_EQ(pop.two_handed_share, 0.3);
  EXPECT_EQ(pop.bent_outward_first_share, 0.3);
  // A population the data do not fully measure is not written.
  Population partial = pop;
  partial.straight_swing_rad.mean = std::nan("");
  st = WritePopulation(Write("p5.yaml", ""), partial);
  EXPECT_NE(st.message().find("measure no `straight_swing_rad`"), std::string::npos)
      << st.message();
  const std::string path = Write("p6.yaml", "");
  ASSERT_TRUE(WritePopulation(path, pop).ok());
  Population back;
  ASSERT_TRUE(ReadPopulation(path, &back).ok());
  EXPECT_EQ(back.two_handed_share, pop.two_handed_share);
  EXPECT_EQ(back.nod_hz.mean, pop.nod_hz.mean);
}

TEST(Population, PeopleDifferAsTheRecordingsSayAndTheSameSeedGivesTheSamePeople) {
  Population pop;
  ASSERT_TRUE(
      ReadPopulation(std::string(DEIXIS_SOURCE_DIR) + "/profiles/scenarios/population.yaml", &pop)
          .ok());
  std::mt19937_64 a(5), b(5);
  double sum = 0, sum2 = 0;
  int styles[3] = {0, 0, 0};
  constexpr int kN = 4000;
  for (int i = 0; i < kN; ++i) {
    const Defaults x = DrawStyle(a, pop), y = DrawStyle(b, pop);
    EXPECT_EQ(x.wave_hz, y.wave_hz);
    EXPECT_EQ(x.wave_style, y.wave_style);
    sum += x.wave_hz;
    sum2 += x.wave_hz * x.wave_hz;
    ++styles[static_cast<int>(x.wave_style)];
  }
  // The draws follow the file (clipped to 0.5-2 Hz, which moves the mean a little).
  const double mean = sum / kN, sd = std::sqrt(sum2 / kN - mean * mean);
  EXPECT_NEAR(mean, pop.wave_hz.mean, 0.05);
  EXPECT_NEAR(sd, pop.wave_hz.sd, 0.06);
  EXPECT_NEAR(styles[2] / double(kN), pop.two_handed_share, 0.03);
  EXPECT_NEAR(styles[1] / double(kN), pop.straight_arm_share, 0.03);
  EXPECT_GT(styles[1] + styles[2], kN / 10)
      << "the population has straight-arm and two-handed wavers";
}

}  // namespace
}  // namespace deixis::sim

namespace deixis::eval {
namespace {

// One user test, as the taps would record it: wave, point at object 1, nod as the answer.
Episode Scripted() {
  Episode e;
  e.objects = {{-0.2f, -0.7f, 3.0f}, {0.2f, -0.7f, 3.0f}};
  e.meant = 1;
  const int64_t s = 1'000'000'000;
  e.truth = {{GKind::kWave, 1 * s, 3 * s},
             {GKind::kPointAt, 5 * s, 7 * s},
             {GKind::kNod, 12 * s, 15 * s, 1}};
  e.recognised = {
      {GKind::kWave, 2 * s, 0.0}, {GKind::kPointAt, 6 * s, 0.0}, {GKind::kNod, 14 * s, 0.0}};
  e.commands = {{1, 1, 2 * s, 0.0}, {2, 0, 6 * s, 0.0}, {3, 0, 14 * s, 0.0}, {4, 5, 14 * s, 0.0}};
  e.started_ns = {{1, 2 * s}, {2, 7 * s}, {3, 14 * s}, {4, 30 * s}};
  e.completed_ns = {{4, 33 * s}};
  e.targets = {{true, {0.25f, -0.7f, 3.1f}, 6 * s, 0.0}};
  e.candidates = {{{{-0.2f, -0.6f, 3.0f}, {0.21f, -0.6f, 3.0f}}, 6 * s, 0.002}};
  e.decisions = {{0, {0.21f, -0.6f, 3.0f}, 14 * s}};
  return e;
}

TEST(Episode, ScoresASuccessfulUserTestLikeThePaper) {
  const EpisodeScore sc = ScoreEpisode(Scripted());
  ASSERT_EQ(sc.gestures.size(), 3u);
  for (const auto& g : sc.gestures) EXPECT_TRUE(g.recognised);
  EXPECT_DOUBLE_EQ(*sc.gestures[0].response_s, -1.0);  // answered a second before the wave ended
  EXPECT_DOUBLE_EQ(*sc.gestures[1].response_s,
                   2.0);  // a point: from its start (robot busy till 7 s)
  EXPECT_DOUBLE_EQ(*sc.gestures[2].response_s, -1.0);
  EXPECT_TRUE(sc.gestures[2].is_answer);
  EXPECT_TRUE(sc.success) << sc.failure;
  EXPECT_NEAR(*sc.pointing_error_m, std::hypot(0.05, 0.1), 1e-6);
  EXPECT_NEAR(*sc.detection_ms, 2.0, 1e-9);
  EXPECT_EQ(sc.false_gestures, 0);
}

TEST(Episode, NamesTheFirstCauseOfAFailure) {
  Episode e = Scripted();
  e.completed_ns.clear();
  EXPECT_EQ(ScoreEpisode(e).failure, "navigation_error");
  e = Scripted();
  e.decisions[0].object = {-0.2f, -0.6f, 3.0f};
  EXPECT_EQ(ScoreEpisode(e).failure, "disambiguation_failure");
  e = Scripted();
  e.candidates[0].centroids = {{-0.2f, -0.6f, 3.0f}};
  EXPECT_EQ(ScoreEpisode(e).failure, "object_not_detected_or_wrong_object");
  e = Scripted();
  e.targets[0].point = {1.0f, -0.7f, 3.0f};
  EXPECT_EQ(ScoreEpisode(e).failure, "wrong_pointing_location");
  e = Scripted();
  e.recognised[1].at_ns = 20'000'000'000;  // long after the point: not its recognition
  const EpisodeScore sc = ScoreEpisode(e);
  EXPECT_EQ(sc.failure, "point_not_recognised");
  EXPECT_FALSE(sc.gestures[1].recognised);
  EXPECT_EQ(sc.false_gestures, 1);
}

}  // namespace
}  // namespace deixis::eval
