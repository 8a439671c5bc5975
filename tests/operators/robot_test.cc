// The simulated robot: commands in order with realistic durations, and safety limits that hold
// whatever a command says.
#include "operators/actuation/sim_robot.h"

#include <gtest/gtest.h>

namespace deixis::robot {
namespace {

using Kind = dialogue::Command::Kind;

TEST(SimRobot, SpeaksWhileItMovesAndRunsEachChannelInOrder) {
  SimRobot r({});
  std::vector<Status> out;
  r.Submit(1, {Kind::kWaveBack, "", {}}, 0, &out);
  r.Submit(2, {Kind::kSay, "Hello!", {}}, 0, &out);
  r.Submit(3, {Kind::kShowObject, "", {0, -0.7f, 1.0f}}, 0, &out);
  r.Submit(4, {Kind::kSay, "Look.", {}}, 0, &out);
  // Accepted and started: the wave and the greeting at once; the show and "Look." wait their turn.
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[1].state, Status::State::kProgress);
  EXPECT_EQ(out[1].command_id, 1u);
  EXPECT_EQ(out[3].state, Status::State::kProgress);
  EXPECT_EQ(out[3].command_id, 2u);
  out.clear();
  r.Advance(10'000'000'000, &out);
  std::vector<std::pair<uint32_t, int64_t>> done;
  for (const auto& s : out)
    if (s.state == Status::State::kCompleted) done.push_back({s.command_id, s.at_ns});
  const int64_t hello = static_cast<int64_t>((0.3 + 0.06 * 6) * 1e9), look = static_cast<int64_t>((0.3 + 0.06 * 5) * 1e9);
  ASSERT_EQ(done.size(), 4u);  // in time order
  EXPECT_EQ(done[0], std::make_pair(2u, hello));
  EXPECT_EQ(done[1], std::make_pair(4u, hello + look));
  EXPECT_EQ(done[2], std::make_pair(1u, int64_t{2'500'000'000}));  // wave back 2.5 s
  EXPECT_EQ(done[3], std::make_pair(3u, int64_t{5'500'000'000}));  // then showing, 3 s
  for (size_t i = 1; i < out.size(); ++i) EXPECT_LE(out[i - 1].at_ns, out[i].at_ns);
  EXPECT_EQ(r.NextEventNs(), -1);
}

// Driving 2.4 m straight ahead at 0.4 m/s with a 0.5 m/s² ramp takes 2.4/0.4 + 0.4/0.5 = 6.8 s.
TEST(SimRobot, DrivesWithAnAccelerationRamp) {
  SimRobot r({});
  std::vector<Status> out;
  r.Submit(1, {Kind::kDriveTo, "", {0, -0.7f, 2.4f}}, 0, &out);
  r.Advance(6'799'000'000, &out);
  EXPECT_NEAR(r.base().z(), 0.0f, 1e-6);  // not there yet
  r.Advance(6'801'000'000, &out);  // (float rounding: within a microsecond of 6.8 s)
  EXPECT_NEAR(r.base().z(), 2.4f, 1e-5);
}

TEST(SimRobot, RefusesAGoalBeyondTheLimitAndSaysWhy) {
  Limits l;
  l.max_goal_distance_m = 5;
  SimRobot r(l);
  std::vector<Status> out;
  r.Submit(7, {Kind::kDriveTo, "", {0, 0, 8}}, 0, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].state, Status::State::kRefused);
  EXPECT_NE(out[0].detail.find("exceeds the 5.0 m limit"), std::string::npos) << out[0].detail;
  EXPECT_EQ(r.NextEventNs(), -1);
  out.clear();
  r.Submit(8, {Kind::kDriveTo, "", {0, 0, std::nanf("")}}, 0, &out);
  EXPECT_EQ(out[0].state, Status::State::kRefused);  // a NaN goal is no goal
}

TEST(SimRobot, TheSpeedLimitHoldsWhateverTheCommand) {
  Limits slow;
  slow.max_base_speed_m_s = 0.2f;
  SimRobot r(slow);
  std::vector<Status> out;
  r.Submit(1, {Kind::kDriveTo, "", {0, 0, 4}}, 0, &out);
  r.Advance(19'000'000'000, &out);  // 4/0.2 = 20 s cruising at least
  EXPECT_NEAR(r.base().z(), 0.0f, 1e-6);
}

TEST(SimRobot, TheHumanoidGetsOffWalksAndShows) {
  SimRobot r({});
  std::vector<Status> out;
  r.Submit(1, {Kind::kGetOff, "", {}}, 0, &out);
  r.Submit(2, {Kind::kWalkTo, "", {0, 0, 0.8f}}, 0, &out);
  r.Submit(3, {Kind::kShowObject, "", {0, 0, 0.8f}}, 0, &out);
  r.Advance(100'000'000'000, &out);
  EXPECT_FALSE(r.humanoid_on_base());
  int completed = 0;
  int64_t last = 0;
  for (const auto& s : out)
    if (s.state == Status::State::kCompleted) {
      ++completed;
      last = s.at_ns;
    }
  EXPECT_EQ(completed, 3);
  EXPECT_EQ(last, static_cast<int64_t>((8.0 + 0.8 / 0.08 + 3.0) * 1e9));
}

}  // namespace
}  // namespace deixis::robot
