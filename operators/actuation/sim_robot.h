// The simulated robot backend (robot::Backend, operators/robot/robot.h): the paper's pair, a
// wheeled base (Wifibot) that carries the sensor and a small humanoid (NAO) that speaks, waves
// back, gets off the base, walks to an object and shows it. Plain logic on a given clock.
//
// Durations (SimRobot): speech 0.3 s + 0.06 s per character (NAO's text-to-speech pace); wave back
// 2.5 s; the base turns at up to `max_turn_rad_s` then drives with an acceleration ramp up to
// `max_base_speed_m_s`; getting off the base 8 s; walking 0.08 m/s (NAO's walk); showing 3 s.
// Two channels, as on the NAO: speech, and motion (the base's and the humanoid's); each runs its
// commands one after another in the order received, and the two run at the same time (the robot
// greets while it waves back, asks while it drives).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "operators/robot/robot.h"

namespace deixis::robot {

struct Limits {
  float max_goal_distance_m = 6.0f;  // a goal further than this from the robot is refused
  float max_base_speed_m_s = 0.4f;   // whatever a command would like
  float base_accel_m_s2 = 0.5f;
  float max_turn_rad_s = 1.0f;
  float walk_speed_m_s = 0.08f;
};

class SimRobot final : public Backend {
 public:
  explicit SimRobot(const Limits& l) : lim_(l) {}
  void Submit(uint32_t id, const robot::Command& c, int64_t now_ns,
              std::vector<Status>* out) override;
  void Advance(int64_t now_ns, std::vector<Status>* out) override;
  int64_t NextEventNs() const override;
  Eigen::Vector3f Position() const override { return base_; }

  // The base is at `p` (camera frame of its start), as a real base's odometry says; the humanoid
  // with it while it is on board.
  void SetBase(const Eigen::Vector3f& p) {
    base_ = {p.x(), base_.y(), p.z()};
    if (on_base_) humanoid_ = base_;
  }
  const Eigen::Vector3f& base() const { return base_; }  // base position, camera frame of its start
  bool humanoid_on_base() const { return on_base_; }
  const Eigen::Vector3f& humanoid() const { return humanoid_; }  // camera frame of its start

 private:
  struct Job {
    uint32_t id;
    robot::Command cmd;
    int64_t start = -1, end = -1;
    bool half_reported = false;
  };
  static constexpr int kVoice = 0, kBody = 1;
  static int64_t NextOf(const Job& j);
  int64_t Duration(const robot::Command& c) const;
  void Start(Job& j, int64_t t, std::vector<Status>* out);
  Limits lim_;
  std::deque<Job> queue_[2];  // kVoice, kBody
  Eigen::Vector3f base_{0, 0, 0}, humanoid_{0, 0, 0};
  float heading_ = 0;  // radians about y, 0 = facing +z
  bool on_base_ = true;
};

}  // namespace deixis::robot
