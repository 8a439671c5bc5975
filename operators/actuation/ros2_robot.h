// The robot backend of a base driven the ROS 2 way (robot::Backend over a BaseLink,
// operators/ros2/ros2_link.h): DriveTo closed-loop on the base's odometry, twist on cmd_vel; the
// humanoid's Says also go to its text-to-speech topic (std_msgs/String: naoqi_driver2's `speech`)
// and its walks to `move_base_simple/goal` (geometry_msgs/PoseStamped, relative to it). NAO's ROS 2
// driver offers no topic for waving back, getting off a base or showing an object, and no status
// when a walk ends, so the humanoid's motions are timed by SimRobot (the NAO's timings) here,
// after the base's real drive; its walk starts where the base really stopped.
//
// Frames: goals are in the camera frame of the robot's start (+x the sensor's left, +z forward:
// SimRobot's); the base's odometry frame is REP 103's (x forward, y left). The first odometry
// received ties the two: the camera's (x, z) at the start is the base's (y, x) then.
//
// The drive (each control tick, `control_hz`): turn on the spot towards the goal while it is more
// than 20° off, then drive with the heading corrected on the way; speed ramps at
// `accel_m_s2` up to `max_speed_m_s` and down as sqrt(2 a d) to rest half the tolerance short of
// the goal, so it stops without overshoot; done at rest within `goal_tolerance_m`. Safety: every
// twist sent is within the speed, turn and acceleration limits; odometry older than
// `odom_timeout_s` sends a zero twist each tick (the base stops within a tick of the timeout) and
// the drive fails after `odom_lost_s`; a drive that takes longer than `drive_timeout_s` fails with
// a zero twist; Stop sends a zero twist.
#pragma once

#include <deque>
#include <memory>

#include "operators/actuation/sim_robot.h"
#include "operators/ros2/ros2_link.h"

namespace deixis::robot {

struct Ros2Limits {
  double max_speed_m_s = 0.4;
  double accel_m_s2 = 0.5;
  double max_turn_rad_s = 1.0;
  double goal_tolerance_m = 0.05;
  double control_hz = 50;
  double odom_timeout_s = 0.1;
  double odom_lost_s = 2.0;
  double drive_timeout_s = 60;
};

class Ros2Robot final : public Backend {
 public:
  Ros2Robot(std::unique_ptr<BaseLink> link, const Ros2Limits& l, const Limits& humanoid);
  void Submit(uint32_t id, const Command& c, int64_t now_ns, std::vector<Status>* out) override;
  void Advance(int64_t now_ns, std::vector<Status>* out) override;
  int64_t NextEventNs() const override;
  Eigen::Vector3f Position() const override;  // the base, in the camera frame of the start

  // The largest twist ever sent (for tests and the report).
  double max_sent_speed() const { return max_v_; }
  double max_sent_turn() const { return max_w_; }

 private:
  struct Job {
    uint32_t id;
    Command cmd;
    bool started = false;
  };
  void StartHead(int64_t now, std::vector<Status>* out);
  void Tick(int64_t now, std::vector<Status>* out);
  void FinishDrive(Status::State s, const std::string& detail, int64_t now,
                   std::vector<Status>* out);
  void Send(double v, double w);
  Pose2 GoalInOdom(const Eigen::Vector3f& g) const;

  std::unique_ptr<BaseLink> link_;
  Ros2Limits lim_;
  SimRobot humanoid_;
  std::deque<Job> body_;  // the motion channel, one after another (the drive is the head's)
  // The drive under way.
  bool have_origin_ = false, have_odom_ = false;
  Pose2 origin_, pose_;
  int64_t odom_at_ = -1, tick_at_ = -1, drive_start_ = -1;
  double v_ = 0, w_ = 0, start_dist_ = 0;
  bool half_reported_ = false;
  double max_v_ = 0, max_w_ = 0;
};

}  // namespace deixis::robot
