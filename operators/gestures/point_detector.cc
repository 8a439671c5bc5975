#include "operators/gestures/point_detector.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace deixis::gestures {

namespace {
constexpr int64_t kMaxLostFrames = 2;
constexpr float kDeg = static_cast<float>(M_PI) / 180.0f;
}  // namespace

Eigen::Vector3f PointDetector::Mean(const std::vector<Sample>& w) {
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  for (const Sample& s : w) m += s.hand;
  return m / static_cast<float>(w.size());
}

float PointDetector::Spread(const std::vector<Sample>& w) {
  const Eigen::Vector3f m = Mean(w);
  float r = 0;
  for (const Sample& s : w) r = std::max(r, (s.hand - m).norm());
  return r;
}

PointDetector::PointDetector(const PointParams& p)
    : p_(p),
      sin_rise_(std::sin(p.max_rise_deg * kDeg)),
      cos_elevation_(std::cos(p.min_elevation_deg * kDeg)) {
  Reset(left_);
  Reset(right_);
}

void PointDetector::Reset(Hold& h) const {
  std::vector<Sample> w = std::move(h.window);
  w.clear();
  if (p_.hold_radius_m > 0) w.reserve(static_cast<size_t>(std::max(p_.frames, 1)) + 1);
  const int64_t rest = h.last_rest;  // the hand's history, not the hold's
  h = Hold{};
  h.window = std::move(w);
  h.last_rest = rest;
}

bool PointDetector::Pose(const ArmInput& a, const Eigen::Vector3f& up) const {
  const Eigen::Vector3f forearm = a.hand - a.elbow;
  const float n = forearm.norm();
  const bool aims_down = n > 1e-3f && forearm.y() <= sin_rise_ * n;
  // The arm (shoulder to hand) at least min_elevation_deg from the trunk's downward axis, without
  // the arc cosine: the angle is at least E when its cosine is at most cos E.
  auto raised = [&] {
    const Eigen::Vector3f arm = a.hand - a.shoulder;
    const float len = arm.norm() * up.norm();
    return len > 1e-6f && -arm.dot(up) <= cos_elevation_ * len;
  };
  const bool far = a.hip_hand > p_.min_hand_hip_m || (p_.min_elevation_deg > 0 && raised());
  return far && a.elbow_angle > p_.min_elbow_rad && aims_down;
}

void PointDetector::Step(Hold& h, Side side, const ArmInput& a, bool pose, bool other_pose,
                         bool other_ok, int64_t index, std::vector<Event>* out) {
  // Frames a hold may miss in a row (lost tracking, or, once recognised, frames that break it).
  const int64_t tolerance =
      h.recognized ? std::max<int64_t>(kMaxLostFrames, p_.gap_frames) : kMaxLostFrames;
  auto end_hold = [&] {
    if (h.recognized) out->push_back({Event::Type::kEnded, side, h.begin, h.last});
    Reset(h);
  };
  if (!a.valid) {
    if (h.count > 0 && index - h.last > tolerance) end_hold();
    return;
  }
  if (h.count > 0 && index - h.last - 1 > tolerance) end_hold();
  const bool radius = p_.hold_radius_m > 0;
  if (radius && !h.recognized) {
    // Not yet recognised: the hold is the run of frames, up to this one, whose hands lie within
    // the radius of their mean. While the hand is still arriving the oldest frames drop out, so
    // the hold begins where the hand came to rest.
    if (!pose) {
      end_hold();
      return;
    }
    h.window.push_back({index, a.hand});
    bool trimmed = false;
    while (h.window.size() > 1 && Spread(h.window) > p_.hold_radius_m) {
      h.window.erase(h.window.begin());
      trimmed = true;
    }
    if (trimmed || h.count == 0) {
      h.begin = h.window.front().index;
      h.count = static_cast<int>(h.window.size());
    } else {
      ++h.count;
    }
    if (h.window.size() > static_cast<size_t>(p_.frames)) h.window.erase(h.window.begin());
  } else {
    bool still = true;
    if (h.count > 0) {
      still = radius ? (a.hand - Mean(h.window)).norm() <= p_.hold_radius_m
                     : (a.hand - h.hand).norm() <= p_.max_hand_step_m;
    }
    if (!pose || !still) {
      // A recognised hold skips a frame that breaks it while the gap allows; the frame then
      // counts as missed (and does not move the window).
      if (h.recognized && p_.gap_frames > 0 && index - h.last <= p_.gap_frames) return;
      end_hold();
      if (!pose) return;  // else a new hold starts at this frame
      if (radius) h.window.push_back({index, a.hand});
    } else if (radius) {
      h.window.push_back({index, a.hand});
      if (h.window.size() > static_cast<size_t>(p_.frames)) h.window.erase(h.window.begin());
    }
    if (h.count == 0) h.begin = index;
    ++h.count;
  }
  h.last = index;
  h.hand = a.hand;
  // from_rest_frames: the hand rested at most that long before the hold began (a rest inside the
  // hold, possible when T_d < rest_m, counts too). Checked on each frame from the F_p-th on, as
  // other_ok is: a hold whose other hand is still coming down is recognised when it arrives.
  const bool from_rest = p_.from_rest_frames <= 0 ||
                         (h.last_rest >= 0 && h.begin - h.last_rest <= p_.from_rest_frames);
  if (!h.recognized && h.count >= p_.frames && !(p_.one_arm && other_pose) && from_rest &&
      other_ok && BodyStill()) {
    h.recognized = true;
    out->push_back({Event::Type::kRecognized, side, h.begin, index});
  }
}

bool PointDetector::BodyStill() const {
  if (p_.still_m <= 0 || torso_.empty()) return true;  // off, or nothing seen against it
  const Eigen::Vector3f& now = torso_.back().at;
  return std::all_of(torso_.begin(), torso_.end(),
                     [&](const Torso& t) { return (t.at - now).norm() <= p_.still_m; });
}

void PointDetector::Push(const FrameInput& f, std::vector<Event>* out) {
  if (f.index == last_index_) return;  // the same frame again: nothing new
  if (last_index_ >= 0 && f.index < last_index_) {
    Flush(last_index_, out);
    left_.last_rest = right_.last_rest = -1;  // the new stream's person has not been seen yet
  }
  last_index_ = f.index;
  const Eigen::Vector3f up = f.body_valid ? f.up : Eigen::Vector3f(0, 1, 0);
  if (p_.still_m > 0) {
    while (!torso_.empty() && torso_.front().index <= f.index - p_.still_frames) torso_.pop_front();
    if (f.left.valid && f.right.valid) {
      // Across the floor: the sensor's vertical out, as features::ComputeBodyAxes' up (a level
      // sensor; a body axis tilting from frame to frame would move a point 3 m away by cm).
      const Eigen::Vector3f m = 0.5f * (f.left.shoulder + f.right.shoulder);
      if (m.allFinite()) torso_.push_back({f.index, Eigen::Vector3f(m.x(), 0, m.z())});
    }
  }
  const bool left = f.left.valid && Pose(f.left, up);
  const bool right = f.right.valid && Pose(f.right, up);
  // At rest: the hand within rest_m of its hip. NaN distances compare false: not at rest.
  auto at_rest = [&](const ArmInput& a) { return a.valid && a.hip_hand < p_.rest_m; };
  if (at_rest(f.left)) left_.last_rest = f.index;
  if (at_rest(f.right)) right_.last_rest = f.index;
  // other_rest_m: the other hand rests, or is not tracked (nothing seen against the point).
  auto other_ok = [&](const ArmInput& o) {
    return p_.other_rest_m <= 0 || !o.valid || o.hip_hand < p_.other_rest_m;
  };
  Step(left_, Side::kLeft, f.left, left, right, other_ok(f.right), f.index, out);
  Step(right_, Side::kRight, f.right, right, left, other_ok(f.left), f.index, out);
}

void PointDetector::Flush(int64_t, std::vector<Event>* out) {
  torso_.clear();
  last_index_ = -1;
  for (auto [h, side] : {std::pair{&left_, Side::kLeft}, std::pair{&right_, Side::kRight}}) {
    if (h->recognized) out->push_back({Event::Type::kEnded, side, h->begin, h->last});
    Reset(*h);
  }
}

}  // namespace deixis::gestures
