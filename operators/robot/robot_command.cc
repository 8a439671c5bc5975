#include "operators/robot/robot.h"

namespace deixis::robot {

using Kind = Command::Kind;

bool FromMessage(msg::RobotAction a, Kind* out) {
  switch (a) {
    case msg::RobotAction::Say:
      *out = Kind::kSay;
      return true;
    case msg::RobotAction::WaveBack:
      *out = Kind::kWaveBack;
      return true;
    case msg::RobotAction::DriveTo:
      *out = Kind::kDriveTo;
      return true;
    case msg::RobotAction::GetOff:
      *out = Kind::kGetOff;
      return true;
    case msg::RobotAction::WalkTo:
      *out = Kind::kWalkTo;
      return true;
    case msg::RobotAction::ShowObject:
      *out = Kind::kShowObject;
      return true;
    case msg::RobotAction::Stop:
      *out = Kind::kStop;
      return true;
  }
  return false;
}

msg::RobotAction ToMessage(Kind k) {
  switch (k) {
    case Kind::kSay:
      return msg::RobotAction::Say;
    case Kind::kWaveBack:
      return msg::RobotAction::WaveBack;
    case Kind::kDriveTo:
      return msg::RobotAction::DriveTo;
    case Kind::kGetOff:
      return msg::RobotAction::GetOff;
    case Kind::kWalkTo:
      return msg::RobotAction::WalkTo;
    case Kind::kShowObject:
      return msg::RobotAction::ShowObject;
    case Kind::kStop:
      return msg::RobotAction::Stop;
  }
  return msg::RobotAction::Say;  // unreachable: every kind is listed
}

msg::RobotState ToMessage(Status::State s) {
  using S = Status::State;
  switch (s) {
    case S::kAccepted:
      return msg::RobotState::Accepted;
    case S::kProgress:
      return msg::RobotState::Progress;
    case S::kCompleted:
      return msg::RobotState::Completed;
    case S::kRefused:
      return msg::RobotState::Refused;
    case S::kFailed:
      return msg::RobotState::Failed;
  }
  return msg::RobotState::Failed;
}

}  // namespace deixis::robot
