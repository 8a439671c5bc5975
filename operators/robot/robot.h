// What the robot is told and what it answers, apart from any robot: the commands the dialogue
// issues (paper 2.2: the NAO speaks, waves back, gets off the Wifibot, walks to the object and
// shows it; the base drives), the statuses a robot reports for them, and the interface a robot
// backend fills (actuation's SimRobot today; a real robot's driver behind the same four calls).
//
// The RobotCommand and RobotStatus messages carry these as msg::RobotAction and msg::RobotState;
// the one mapping between the two is here (FromMessage / ToMessage), by name, so that reordering
// either enum cannot silently turn a "say" into a "drive to".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "messages/robot_generated.h"

namespace deixis::robot {

struct Command {
  // kStop halts every motion and speech where it is and drops what is queued: the dialogue never
  // issues it; a supervisor or an operator's panic button may.
  enum class Kind { kSay, kWaveBack, kDriveTo, kGetOff, kWalkTo, kShowObject, kStop } kind;
  std::string text;               // kSay
  Eigen::Vector3f goal{0, 0, 0};  // kDriveTo, kWalkTo, kShowObject
};

struct Status {
  enum class State { kAccepted, kProgress, kCompleted, kRefused, kFailed } state;
  uint32_t command_id;
  Command::Kind kind;
  float progress;
  std::string detail;
  int64_t at_ns;
  int raw_action = -1;  // >= 0: the command's action as received, when it is none of the kinds
};

class Backend {
 public:
  virtual ~Backend() = default;
  // Accepts (or refuses, with the reason) a command at `now`.
  virtual void Submit(uint32_t id, const Command& c, int64_t now_ns, std::vector<Status>* out) = 0;
  // Advances to `now` and reports what started, progressed and finished.
  virtual void Advance(int64_t now_ns, std::vector<Status>* out) = 0;
  // When something will next happen (-1: nothing pending).
  virtual int64_t NextEventNs() const = 0;
  // Where the robot (its base) is now, in the frame of the goals.
  virtual Eigen::Vector3f Position() const = 0;
};

// The message's action as a command kind; false for a value that is none of them (a newer or a
// corrupted sender), which actuation refuses.
bool FromMessage(msg::RobotAction a, Command::Kind* out);
msg::RobotAction ToMessage(Command::Kind k);
msg::RobotState ToMessage(Status::State s);

}  // namespace deixis::robot
