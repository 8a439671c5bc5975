#include "operators/actuation/ros2_robot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace deixis::robot {

using Kind = Command::Kind;

namespace {
constexpr double kTurnOnTheSpot = 20.0 * M_PI / 180.0;  // rad; further off: turn before driving
constexpr double kHeadingGain = 2.0;                    // rad/s of turn per rad of heading error
int64_t Ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
}  // namespace

Ros2Robot::Ros2Robot(std::unique_ptr<BaseLink> link, const Ros2Limits& l, const Limits& humanoid)
    : link_(std::move(link)), lim_(l), humanoid_(humanoid) {}

Eigen::Vector3f Ros2Robot::Position() const {
  if (!have_origin_ || !have_odom_) return Eigen::Vector3f::Zero();
  // The base's pose relative to where it started, as the start's camera frame (x left, z fwd).
  const double dx = pose_.x - origin_.x, dy = pose_.y - origin_.y;
  const double c = std::cos(origin_.yaw), s = std::sin(origin_.yaw);
  const double fwd = c * dx + s * dy, left = -s * dx + c * dy;
  return {static_cast<float>(left), 0.0f, static_cast<float>(fwd)};
}

Pose2 Ros2Robot::GoalInOdom(const Eigen::Vector3f& g) const {
  const double fwd = g.z(), left = g.x();
  const double c = std::cos(origin_.yaw), s = std::sin(origin_.yaw);
  return {origin_.x + c * fwd - s * left, origin_.y + s * fwd + c * left, 0};
}

void Ros2Robot::Send(double v, double w) {
  // The limits hold for every twist that leaves, whatever computed it.
  v = std::clamp(v, -lim_.max_speed_m_s, lim_.max_speed_m_s);
  w = std::clamp(w, -lim_.max_turn_rad_s, lim_.max_turn_rad_s);
  if (!std::isfinite(v) || !std::isfinite(w)) v = w = 0;
  max_v_ = std::max(max_v_, std::fabs(v));
  max_w_ = std::max(max_w_, std::fabs(w));
  (void)link_->SendTwist(v, w);
  v_ = v;
  w_ = w;
}

void Ros2Robot::Submit(uint32_t id, const Command& c, int64_t now, std::vector<Status>* out) {
  Advance(now, out);
  if (c.kind == Kind::kSay) {
    if (::deixis::Status st = link_->SendSpeech(c.text); !st.ok()) {
      out->push_back({Status::State::kFailed, id, c.kind, 0, st.message(), now});
      return;
    }
    humanoid_.Submit(id, c, now, out);  // its speaking time
    return;
  }
  if (c.kind == Kind::kStop) {
    // The base stops where it is; what waits on the motion channel is dropped.
    for (size_t k = 0; k < body_.size(); ++k) {
      const Job& j = body_[k];
      if (k == 0 && j.started && j.cmd.kind != Kind::kDriveTo) continue;  // the humanoid's Stop
      out->push_back({Status::State::kFailed, j.id, j.cmd.kind, 0,
                      k == 0 && j.started ? fmt::format("stopped by command {}", id)
                                          : fmt::format("dropped by command {}", id),
                      now});
    }
    if (!body_.empty() && body_.front().cmd.kind == Kind::kDriveTo) Send(0, 0);
    body_.clear();
    drive_start_ = -1;
    humanoid_.Submit(id, c, now, out);  // stops the humanoid, then says the Stop is done
    return;
  }
  out->push_back({Status::State::kAccepted, id, c.kind, 0, "", now});
  body_.push_back({id, c});
  if (body_.size() == 1) StartHead(now, out);
}

void Ros2Robot::StartHead(int64_t now, std::vector<Status>* out) {
  while (!body_.empty() && !body_.front().started) {
    Job& j = body_.front();
    j.started = true;
    if (j.cmd.kind == Kind::kDriveTo) {
      out->push_back({Status::State::kProgress, j.id, j.cmd.kind, 0, "started", now});
      drive_start_ = now;
      tick_at_ = now;
      half_reported_ = false;
      start_dist_ = -1;
      Tick(now, out);
      return;
    }
    // The humanoid's walk goes to its driver too, relative to where it stands (it got off
    // facing the way the base faced at the start: +z of the goals' frame); SimRobot times it.
    if (j.cmd.kind == Kind::kWalkTo) {
      const Eigen::Vector3f d = j.cmd.goal - humanoid_.humanoid();
      if (::deixis::Status st = link_->SendWalkGoal(d.z(), d.x()); !st.ok())
        out->push_back({Status::State::kProgress, j.id, j.cmd.kind, 0, st.message(), now});
    }
    // The humanoid's: SimRobot accepts it again, which was said already.
    std::vector<Status> s;
    humanoid_.Submit(j.id, j.cmd, now, &s);
    bool done = false;
    for (auto& x : s) {
      if (x.state == Status::State::kAccepted) continue;
      done |= x.state == Status::State::kRefused || x.state == Status::State::kFailed ||
              x.state == Status::State::kCompleted;
      out->push_back(x);
    }
    if (!done) return;
    body_.pop_front();
  }
}

void Ros2Robot::FinishDrive(Status::State s, const std::string& detail, int64_t now,
                            std::vector<Status>* out) {
  Send(0, 0);
  const Job j = body_.front();
  out->push_back({s, j.id, j.cmd.kind, s == Status::State::kCompleted ? 1.0f : 0.0f, detail, now});
  body_.pop_front();
  drive_start_ = -1;
  humanoid_.SetBase(Position());  // the humanoid gets off where the base really is
  StartHead(now, out);
}

void Ros2Robot::Tick(int64_t now, std::vector<Status>* out) {
  const Job& j = body_.front();
  const double dt = std::max(1e-3, (now - tick_at_) / 1e9);
  tick_at_ = now;
  if (!have_odom_ || now - odom_at_ > Ns(lim_.odom_timeout_s)) {
    Send(0, 0);  // no fresh odometry: stand still, every tick
    const int64_t since = have_odom_ ? std::max(odom_at_, drive_start_) : drive_start_;
    if (now - since > Ns(lim_.odom_lost_s))
      FinishDrive(Status::State::kFailed,
                  fmt::format("no odometry from the base for {:.1f} s", (now - since) / 1e9), now,
                  out);
    return;
  }
  if (now - drive_start_ > Ns(lim_.drive_timeout_s)) {
    FinishDrive(Status::State::kFailed,
                fmt::format("not there after {:.0f} s", lim_.drive_timeout_s), now, out);
    return;
  }
  const Pose2 goal = GoalInOdom(j.cmd.goal);
  const double dx = goal.x - pose_.x, dy = goal.y - pose_.y, dist = std::hypot(dx, dy);
  if (start_dist_ < 0) start_dist_ = dist;
  if (dist <= lim_.goal_tolerance_m) {
    // There: brake at the acceleration limit to rest, then done (never a jump to zero).
    if (v_ <= lim_.accel_m_s2 * dt + 1e-9) {
      FinishDrive(Status::State::kCompleted, "", now, out);
      return;
    }
    Send(std::max(0.0, v_ - lim_.accel_m_s2 * dt), 0);
    return;
  }
  if (!half_reported_ && dist <= 0.5 * start_dist_) {
    half_reported_ = true;
    out->push_back({Status::State::kProgress, j.id, j.cmd.kind, 0.5f, "", now});
  }
  const double err = std::remainder(std::atan2(dy, dx) - pose_.yaw, 2.0 * M_PI);
  // Speed: what brakes to rest at the goal, no more than the limit, on the heading's share.
  double v = std::fabs(err) > kTurnOnTheSpot
                 ? 0.0
                 : std::min(lim_.max_speed_m_s,
                            std::sqrt(2.0 * lim_.accel_m_s2 *
                                      std::max(0.0, dist - 0.5 * lim_.goal_tolerance_m))) *
                       std::cos(err);
  v = std::clamp(v, v_ - lim_.accel_m_s2 * dt, v_ + lim_.accel_m_s2 * dt);
  v = std::max(0.0, v);
  const double w = std::clamp(kHeadingGain * err, -lim_.max_turn_rad_s, lim_.max_turn_rad_s);
  Send(v, w);
}

void Ros2Robot::Advance(int64_t now, std::vector<Status>* out) {
  Pose2 p;
  if (link_->TakeOdometry(&p)) {
    pose_ = p;
    odom_at_ = now;
    have_odom_ = true;
    if (!have_origin_) origin_ = p, have_origin_ = true;
  }
  std::vector<Status> s;
  humanoid_.Advance(now, &s);
  for (auto& x : s) {
    out->push_back(x);
    const bool head = !body_.empty() && body_.front().started && body_.front().id == x.command_id;
    if (head && (x.state == Status::State::kCompleted || x.state == Status::State::kFailed)) {
      body_.pop_front();
      StartHead(now, out);
    }
  }
  if (drive_start_ >= 0 && now >= tick_at_ + Ns(1.0 / lim_.control_hz)) Tick(now, out);
}

int64_t Ros2Robot::NextEventNs() const {
  const int64_t h = humanoid_.NextEventNs();
  if (drive_start_ < 0) return h;
  const int64_t t = tick_at_ + Ns(1.0 / lim_.control_hz);
  return h < 0 ? t : std::min(h, t);
}

}  // namespace deixis::robot
