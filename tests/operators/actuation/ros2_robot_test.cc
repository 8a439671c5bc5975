// The ROS 2 backend's control on a simulated link: a unicycle base that integrates each twist and
// answers with its odometry (the wire itself is tested live: tests/live/live_ros2_test.sh).
#include "operators/actuation/ros2_robot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace deixis::robot {
namespace {

struct FakeBase final : BaseLink {
  Pose2 pose;
  double v = 0, w = 0, max_v = 0, max_w = 0;
  bool odometry = true;  // false: the driver stopped publishing
  std::vector<std::string> said;
  int twists = 0;
  ::deixis::Status SendTwist(double fv, double fw) override {
    v = fv, w = fw;
    max_v = std::max(max_v, std::fabs(v));
    max_w = std::max(max_w, std::fabs(w));
    ++twists;
    return OkStatus();
  }
  bool TakeOdometry(Pose2* p) override {
    if (!odometry) return false;
    *p = pose;
    return true;
  }
  ::deixis::Status SendSpeech(const std::string& t) override {
    said.push_back(t);
    return OkStatus();
  }
  std::vector<std::pair<double, double>> walks;
  ::deixis::Status SendWalkGoal(double fwd, double left) override {
    walks.push_back({fwd, left});
    return OkStatus();
  }
  void Integrate(double dt) {
    pose.x += v * std::cos(pose.yaw) * dt;
    pose.y += v * std::sin(pose.yaw) * dt;
    pose.yaw += w * dt;
  }
};

struct Rig {
  FakeBase* base;
  Ros2Robot robot;
  std::vector<Status> out;
  int64_t now = 0;
  explicit Rig(std::unique_ptr<FakeBase> b = std::make_unique<FakeBase>())
      : base(b.get()), robot(std::move(b), Ros2Limits{}, Limits{}) {}
  // Runs the backend's events and the base's physics (5 ms steps) until `t`.
  void RunTo(int64_t t) {
    while (now < t) {
      now += 5'000'000;
      base->Integrate(0.005);
      const int64_t next = robot.NextEventNs();
      if (next >= 0 && next <= now) robot.Advance(now, &out);
    }
  }
  const Status* Last(uint32_t id) const {
    const Status* s = nullptr;
    for (const auto& x : out)
      if (x.command_id == id) s = &x;
    return s;
  }
};

TEST(Ros2Robot, DrivesToTheGoalOnItsOdometryWithinTheLimits) {
  Rig r;
  r.base->pose = {5.0, -1.0, 0.3};  // odometry does not start at zero
  r.robot.Advance(0, &r.out);       // the first odometry ties the frames
  // 0.5 m to the sensor's left, 2 m ahead, in the camera frame of the start.
  r.robot.Submit(1, {Command::Kind::kDriveTo, "", {0.5f, 0.0f, 2.0f}}, 0, &r.out);
  r.RunTo(20'000'000'000);
  ASSERT_NE(r.Last(1), nullptr);
  EXPECT_EQ(r.Last(1)->state, Status::State::kCompleted) << r.Last(1)->detail;
  const Eigen::Vector3f p = r.robot.Position();
  EXPECT_NEAR(p.x(), 0.5f, 0.05f);
  EXPECT_NEAR(p.z(), 2.0f, 0.05f);
  EXPECT_LE(r.base->max_v, 0.4 + 1e-9);
  EXPECT_LE(r.base->max_w, 1.0 + 1e-9);
  EXPECT_EQ(r.base->v, 0.0);  // at rest at the end
}

TEST(Ros2Robot, StaleOdometryStopsTheBaseAtTheNextTickAndALostOneFailsTheDrive) {
  Rig r;
  r.robot.Advance(0, &r.out);
  r.robot.Submit(1, {Command::Kind::kDriveTo, "", {0.0f, 0.0f, 3.0f}}, 0, &r.out);
  r.RunTo(2'000'000'000);
  ASSERT_GT(r.base->v, 0.3);
  r.base->odometry = false;
  const int64_t cut = r.now;
  int64_t stopped = -1;
  while (r.now < cut + 3'000'000'000) {
    r.RunTo(r.now + 5'000'000);
    if (stopped < 0 && r.base->v == 0.0) stopped = r.now;
  }
  ASSERT_GE(stopped, 0);
  EXPECT_LE(stopped - cut, 150'000'000) << "stopped " << (stopped - cut) / 1e6 << " ms after";
  ASSERT_NE(r.Last(1), nullptr);
  EXPECT_EQ(r.Last(1)->state, Status::State::kFailed);
  EXPECT_NE(r.Last(1)->detail.find("no odometry"), std::string::npos) << r.Last(1)->detail;
}

TEST(Ros2Robot, TheHumanoidWaitsForTheDriveAndSaysGoToItsSpeechTopic) {
  Rig r;
  r.robot.Advance(0, &r.out);
  r.robot.Submit(1, {Command::Kind::kDriveTo, "", {0.0f, 0.0f, 1.0f}}, 0, &r.out);
  r.robot.Submit(2, {Command::Kind::kGetOff, "", {}}, 0, &r.out);
  r.robot.Submit(3, {Command::Kind::kSay, "Is it the biggest one?", {}}, 0, &r.out);
  ASSERT_EQ(r.base->said.size(), 1u);  // at once, while the base drives
  r.RunTo(30'000'000'000);
  int64_t drive_done = -1, getoff_started = -1;
  for (const auto& s : r.out) {
    if (s.command_id == 1 && s.state == Status::State::kCompleted) drive_done = s.at_ns;
    if (s.command_id == 2 && s.state == Status::State::kProgress && getoff_started < 0)
      getoff_started = s.at_ns;
  }
  ASSERT_GE(drive_done, 0);
  EXPECT_GE(getoff_started, drive_done);
  ASSERT_NE(r.Last(2), nullptr);
  EXPECT_EQ(r.Last(2)->state, Status::State::kCompleted);
  int accepted = 0;
  for (const auto& s : r.out) accepted += s.command_id == 2 && s.state == Status::State::kAccepted;
  EXPECT_EQ(accepted, 1);
  // Off the base where it really stopped, the humanoid walks to the object: the goal goes to its
  // driver relative to where it stands (x forward, y left).
  r.robot.Submit(4, {Command::Kind::kWalkTo, "", {0.3f, 0.0f, 1.5f}}, r.now, &r.out);
  ASSERT_EQ(r.base->walks.size(), 1u);
  EXPECT_NEAR(r.base->walks[0].first, 0.5, 0.06);
  EXPECT_NEAR(r.base->walks[0].second, 0.3, 0.06);
}

TEST(Ros2Robot, StopHaltsTheBaseAndDropsWhatWaits) {
  Rig r;
  r.robot.Advance(0, &r.out);
  r.robot.Submit(1, {Command::Kind::kDriveTo, "", {0.0f, 0.0f, 3.0f}}, 0, &r.out);
  r.robot.Submit(2, {Command::Kind::kGetOff, "", {}}, 0, &r.out);
  r.RunTo(2'000'000'000);
  r.robot.Submit(3, {Command::Kind::kStop, "", {}}, r.now, &r.out);
  EXPECT_EQ(r.base->v, 0.0);
  EXPECT_EQ(r.Last(1)->state, Status::State::kFailed);
  EXPECT_EQ(r.Last(2)->state, Status::State::kFailed);
  EXPECT_EQ(r.Last(3)->state, Status::State::kCompleted);
  const int twists = r.base->twists;
  r.RunTo(4'000'000'000);
  EXPECT_EQ(r.base->twists, twists);  // nothing more is sent
}

}  // namespace
}  // namespace deixis::robot
