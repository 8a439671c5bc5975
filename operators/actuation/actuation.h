// actuation: executes robot commands on a backend and reports their progress.
//
// Inputs
//   commands  RobotCommand  what to say and do
// Outputs
//   status    RobotStatus   accepted / refused (with the reason), started, half-way, completed
// Parameters: the fields of `Options` below, declared once with their ranges and docs in
// actuation.cc (deixis describe, docs/operators.md). The backend is the simulated Wifibot + NAO;
// a real robot implements robot::Backend; `ros2` drives a base the ROS 2 way (ros2_robot.h:
// geometry_msgs/Twist on rt/cmd_vel, closed loop on nav_msgs/Odometry from rt/odom, the Says on the
// humanoid's rt/speech) in ROS_DOMAIN_ID `ros2_domain`, with the humanoid's motions simulated.
// Every command is checked first, whatever it says (command_guard.h: finite goals within
// max_goal_distance_m of the robot in all three axes, Say length and rate); a refused one is a
// RobotStatus Refused and a health event. Says are spoken by espeak-ng: `device` (the sound card),
// `wav` (say_<id>.wav in speech_dir), `auto` (the sound card when the machine has one, else WAV
// files when speech_dir is set) or `none`. espeak-ng runs beside the graph (never waited for in
// Process); one that fails is a health event.
#pragma once

#include <memory>
#include <string>

#include "graph/operator.h"
#include "operators/actuation/command_guard.h"
#include "operators/actuation/sim_robot.h"

namespace deixis::ops {

class Actuation final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::RobotCommand> kCommands{"commands", "robot commands"};
  static constexpr graph::Output<msg::RobotStatus> kStatus{"status", "command progress"};
  struct Options {
    std::string backend = "sim";
    double max_goal_distance_m = 6.0;
    double max_base_speed_m_s = 0.4;
    std::string speech_out = "auto";
    std::string speech_dir;
    // backend ros2 (ros2_robot.h)
    int64_t ros2_domain = 0;
    std::string ros2_cmd_vel = "cmd_vel", ros2_odom = "odom", ros2_speech = "speech";
    std::string ros2_walk_goal = "move_base_simple/goal";
    double base_accel_m_s2 = 0.5;
    double max_turn_rad_s = 1.0;
    double goal_tolerance_m = 0.05;
    double odom_timeout_ms = 100;
  };
  static graph::Contract GetContract();

  explicit Actuation(const graph::Params& p);
  explicit Actuation(const Options& o);
  Status Open(graph::Context& ctx) override;
  Status Process(graph::Context& ctx) override;
  Status OnTimer(graph::Context& ctx) override;
  Status Close(graph::Context& ctx) override;

 private:
  void Publish(graph::Context& ctx);
  void Reap(graph::Context& ctx, bool wait);
  std::string speech_out_, speech_dir_;
  std::vector<int> speaking_;  // espeak-ng processes not yet collected
  Options options_;
  std::unique_ptr<robot::Backend> backend_;
  robot::CommandGuard guard_{robot::GuardLimits{}};
  std::vector<robot::Status> out_;
  int64_t scheduled_ = -1;
};

}  // namespace deixis::ops
