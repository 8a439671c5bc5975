#include "operators/actuation/sim_robot.h"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>

namespace deixis::robot {

using Kind = robot::Command::Kind;

namespace {
int64_t Seconds(double s) { return static_cast<int64_t>(s * 1e9); }
}  // namespace

int64_t SimRobot::Duration(const robot::Command& c) const {
  switch (c.kind) {
    case Kind::kSay:
      return Seconds(0.3 + 0.06 * c.text.size());
    case Kind::kWaveBack:
      return Seconds(2.5);
    case Kind::kGetOff:
      return on_base_ ? Seconds(8.0) : 0;
    case Kind::kShowObject:
      return Seconds(3.0);
    case Kind::kStop:
      return 0;
    case Kind::kWalkTo: {
      Eigen::Vector3f d = c.goal - humanoid_;
      d.y() = 0;
      return Seconds(d.norm() / lim_.walk_speed_m_s);
    }
    case Kind::kDriveTo: {
      Eigen::Vector3f d = c.goal - base_;
      d.y() = 0;
      const float dist = d.norm();
      float turn = dist > 1e-3f ? std::fabs(std::remainder(std::atan2(d.x(), d.z()) - heading_,
                                                           2.0f * static_cast<float>(M_PI)))
                                : 0;
      // Trapezoidal speed profile: accelerate, cruise, brake.
      const float v = lim_.max_base_speed_m_s, a = lim_.base_accel_m_s2;
      const float ramp = v * v / a;  // distance spent accelerating and braking
      const double drive = dist >= ramp ? dist / v + v / a : 2.0 * std::sqrt(dist / a);
      return Seconds(turn / lim_.max_turn_rad_s + drive);
    }
  }
  return 0;
}

void SimRobot::Submit(uint32_t id, const robot::Command& c, int64_t now, std::vector<Status>* out) {
  if (c.kind == Kind::kStop) {
    // What runs stops where it is (a drive or a walk at the share of its way it has gone); what
    // waits is dropped; each is reported Failed, then the Stop itself done.
    Advance(now, out);
    out->push_back({Status::State::kAccepted, id, c.kind, 0, "", now});
    for (auto& q : queue_) {
      for (size_t k = 0; k < q.size(); ++k) {
        Job& j = q[k];
        if (k == 0 && j.start >= 0 && j.end > j.start) {
          const float f = std::clamp(
              static_cast<float>(now - j.start) / static_cast<float>(j.end - j.start), 0.0f, 1.0f);
          if (j.cmd.kind == Kind::kDriveTo) {
            Eigen::Vector3f d = j.cmd.goal - base_;
            d.y() = 0;
            if (d.norm() > 1e-3f) heading_ = std::atan2(d.x(), d.z());
            base_ += f * d;
            if (on_base_) humanoid_ = base_;
          } else if (j.cmd.kind == Kind::kWalkTo) {
            Eigen::Vector3f d = j.cmd.goal - humanoid_;
            d.y() = 0;
            humanoid_ += f * d;
          }
        }
        out->push_back({Status::State::kFailed, j.id, j.cmd.kind, 0,
                        k == 0 && j.start >= 0 ? fmt::format("stopped by command {}", id)
                                               : fmt::format("dropped by command {}", id),
                        now});
      }
      q.clear();
    }
    out->push_back({Status::State::kCompleted, id, c.kind, 1.0f, "", now});
    return;
  }
  if (c.kind == Kind::kDriveTo || c.kind == Kind::kWalkTo) {
    // Safety: the goal must be near where the robot will be when it starts (its last goal).
    Eigen::Vector3f from = c.kind == Kind::kDriveTo ? base_ : humanoid_;
    for (const Job& j : queue_[kBody])
      if (j.cmd.kind == c.kind) from = j.cmd.goal;
    Eigen::Vector3f d = c.goal - from;
    d.y() = 0;
    if (!c.goal.allFinite() || d.norm() > lim_.max_goal_distance_m) {
      out->push_back({Status::State::kRefused, id, c.kind, 0,
                      fmt::format("goal {:.2f} m away exceeds the {:.1f} m limit", d.norm(),
                                  lim_.max_goal_distance_m),
                      now});
      return;
    }
  }
  out->push_back({Status::State::kAccepted, id, c.kind, 0, "", now});
  auto& q = queue_[c.kind == Kind::kSay ? kVoice : kBody];
  q.push_back({id, c});
  if (q.size() == 1) Start(q.front(), now, out);
}

void SimRobot::Start(Job& j, int64_t t, std::vector<Status>* out) {
  j.start = t;
  j.end = t + Duration(j.cmd);
  out->push_back({Status::State::kProgress, j.id, j.cmd.kind, 0, "started", t});
}

void SimRobot::Advance(int64_t now, std::vector<Status>* out) {
  // The two channels advance in time order, so that statuses come out sorted.
  for (;;) {
    int c = -1;
    int64_t best = INT64_MAX;
    for (int k = 0; k < 2; ++k)
      if (!queue_[k].empty()) {
        const int64_t t = NextOf(queue_[k].front());
        if (t <= now && t < best) best = t, c = k;
      }
    if (c < 0) return;
    auto& q = queue_[c];
    Job& j = q.front();
    if (!j.half_reported && j.end > j.start && best < j.end) {
      j.half_reported = true;
      out->push_back({Status::State::kProgress, j.id, j.cmd.kind, 0.5f, "", best});
      continue;
    }
    switch (j.cmd.kind) {
      case Kind::kDriveTo: {
        Eigen::Vector3f d = j.cmd.goal - base_;
        if (d.norm() > 1e-3f) heading_ = std::atan2(d.x(), d.z());
        base_ = {j.cmd.goal.x(), base_.y(), j.cmd.goal.z()};
        if (on_base_) humanoid_ = base_;
        break;
      }
      case Kind::kGetOff:
        on_base_ = false;
        break;
      case Kind::kWalkTo:
        humanoid_ = {j.cmd.goal.x(), humanoid_.y(), j.cmd.goal.z()};
        break;
      default:
        break;
    }
    out->push_back({Status::State::kCompleted, j.id, j.cmd.kind, 1.0f, "", j.end});
    const int64_t t = j.end;
    q.pop_front();
    if (!q.empty()) Start(q.front(), t, out);
  }
}

int64_t SimRobot::NextOf(const Job& j) {
  return j.half_reported || j.end == j.start ? j.end : j.start + (j.end - j.start) / 2;
}

int64_t SimRobot::NextEventNs() const {
  int64_t t = -1;
  for (const auto& q : queue_)
    if (!q.empty()) t = t < 0 ? NextOf(q.front()) : std::min(t, NextOf(q.front()));
  return t;
}

}  // namespace deixis::robot
