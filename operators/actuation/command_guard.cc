#include "operators/actuation/command_guard.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace deixis::robot {

bool CommandGuard::Allow(const robot::Command& c, const Eigen::Vector3f& robot, int64_t now_ns,
                         std::string* why) {
  using Kind = robot::Command::Kind;
  switch (c.kind) {
    case Kind::kDriveTo:
    case Kind::kWalkTo:
    case Kind::kShowObject: {
      if (!c.goal.allFinite()) {
        *why = "goal is not a finite position";
        return false;
      }
      const float d = (c.goal - robot).norm();
      if (!(d <= lim_.workspace_m)) {
        *why = fmt::format(
            "goal ({:.2f}, {:.2f}, {:.2f}) is {:.2f} m from the robot, outside its {:.1f} m "
            "workspace",
            c.goal.x(), c.goal.y(), c.goal.z(), d, lim_.workspace_m);
        return false;
      }
      return true;
    }
    case Kind::kSay: {
      if (static_cast<int>(c.text.size()) > lim_.max_say_chars) {
        *why = fmt::format("Say of {} characters (at most {})", c.text.size(), lim_.max_say_chars);
        return false;
      }
      if (last_ns_ >= 0 && now_ns > last_ns_)
        tokens_ =
            std::min(lim_.say_burst,
                     tokens_ + lim_.says_per_s * static_cast<float>((now_ns - last_ns_) / 1e9));
      last_ns_ = std::max(last_ns_, now_ns);
      if (tokens_ < 1.0f) {
        *why = fmt::format("too many Says: at most {:.0f} at once and {:.1f} a second",
                           lim_.say_burst, lim_.says_per_s);
        return false;
      }
      tokens_ -= 1.0f;
      return true;
    }
    case Kind::kWaveBack:
    case Kind::kGetOff:
    case Kind::kStop:  // never refused, never rate-limited: stopping is always safe
      return true;
  }
  *why = "unknown command kind";
  return false;
}

}  // namespace deixis::robot
