// Safety at the robot's edge: every command is checked where it enters actuation, before any
// backend (simulated or real) sees it. Plain logic on a given clock.
//
// - A goal (DriveTo, WalkTo, ShowObject) must be finite in every coordinate and within
//   `workspace_m` of where the robot is now (all three axes: y = 1e30 was accepted when only the
//   floor distance was checked), measured from the robot's own position, never from the last
//   goal (ten chained DriveTo goals 5.9 m apart were each "within 6 m").
// - A Say must hold at most `max_say_chars` characters, and Says are rate-limited: a bucket of
//   `say_burst` that refills at `says_per_s` (the dialogue says at most three things at once; a
//   stranger's forty Says in a row are not all spoken).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "operators/robot/robot.h"

namespace deixis::robot {

struct GuardLimits {
  float workspace_m = 6.0f;
  int max_say_chars = 300;
  float say_burst = 6.0f;
  float says_per_s = 0.5f;
};

class CommandGuard {
 public:
  explicit CommandGuard(const GuardLimits& l) : lim_(l), tokens_(l.say_burst) {}
  // True when `c` may go to the robot at `now_ns` with the robot at `robot`; else false and why.
  bool Allow(const robot::Command& c, const Eigen::Vector3f& robot, int64_t now_ns,
             std::string* why);

 private:
  GuardLimits lim_;
  float tokens_;
  int64_t last_ns_ = -1;
};

}  // namespace deixis::robot
