// actuation: executes robot commands on a backend and reports their progress.
//
// Inputs
//   commands  RobotCommand  what to say and do
// Outputs
//   status    RobotStatus   accepted / refused (with the reason), started, half-way, completed
// Parameters
//   backend              string  sim (the simulated Wifibot + NAO); a real robot backend implements
//                                robot::Backend
//   max_goal_distance_m  double  goals further than this from the robot (all three axes) are
//   refused
//                                whatever the command says; every command is checked first
//                                (command_guard.h: finite goals, the workspace, Say length and
//                                rate) and a refused one is a RobotStatus Refused and a health
//                                event
//   max_base_speed_m_s   double  the base never drives faster
//   speech_out           string  where the robot's Says are spoken by espeak-ng: `device` (the
//   sound
//                                card), `wav` (files in speech_dir), `auto` (the sound card when
//                                the machine has one, else WAV files when speech_dir is set),
//                                `none`
//   speech_dir           path    the WAV files' folder (say_<id>.wav)
// espeak-ng runs beside the graph (never waited for in Process); one that fails is a health event.
#pragma once

#include <memory>

#include "graph/operator.h"
#include "operators/actuation/command_guard.h"
#include "operators/actuation/sim_robot.h"

namespace deixis::ops {

class Actuation final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::RobotCommand> kCommands{"commands", "robot commands"};
  static constexpr graph::Output<msg::RobotStatus> kStatus{"status", "command progress"};
  static graph::Contract GetContract();

  explicit Actuation(const graph::Params& p);
  Status Process(graph::Context& ctx) override;
  Status OnTimer(graph::Context& ctx) override;
  Status Close(graph::Context& ctx) override;

 private:
  void Publish(graph::Context& ctx);
  void Reap(graph::Context& ctx, bool wait);
  std::string speech_out_, speech_dir_;
  std::vector<int> speaking_;  // espeak-ng processes not yet collected
  std::unique_ptr<robot::Backend> backend_;
  robot::CommandGuard guard_{robot::GuardLimits{}};
  std::vector<robot::Status> out_;
  int64_t scheduled_ = -1;
};

}  // namespace deixis::ops
