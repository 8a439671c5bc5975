#include "operators/gestures/features.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::features {

using kinect::Joint;

// In double: acos is ill-conditioned near 0 and π (a straight, pointing arm), where float loses
// about 1e-5 rad.
float JointAngle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3d u = (a - b).cast<double>(), v = (c - b).cast<double>();
  const double nu = u.norm(), nv = v.norm();
  if (!(nu > 0) || !(nv > 0)) return std::numeric_limits<float>::quiet_NaN();
  return static_cast<float>(std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0)));
}

BodyAxes ComputeBodyAxes(const kinect::Skeleton& s, kinect::Tracking min_tracking) {
  BodyAxes b;
  for (int j : {static_cast<int>(Joint::kShoulderLeft), static_cast<int>(Joint::kShoulderRight)})
    if (!s.Usable(j, min_tracking)) return b;
  // Up is the sensor's vertical, not the spine: the spine joints of a Kinect v1-era skeleton jump
  // when the hands pass in front of the torso (MSR Action3D's claps tilt neck − spine base by
  // 30° and more), and "raised" means above the shoulder against gravity anyway.
  const Eigen::Vector3f up(0, 1, 0);
  Eigen::Vector3f across = s.joint[Joint::kShoulderRight] - s.joint[Joint::kShoulderLeft];
  across -= across.dot(up) * up;
  if (!(across.norm() > 0.05f)) return b;
  b.up = up;
  b.lateral = across.normalized();
  b.valid = true;
  return b;
}

void BodyAxesMedian::Reset() {
  ring_.clear();
  for (auto& v : sorted_) v.clear();
  next_ = 0;
  missing_ = 0;
}

BodyAxes BodyAxesMedian::Push(const BodyAxes& a) {
  if (frames_ <= 1) return a;
  if (!a.valid || !a.lateral.allFinite() || !a.up.allFinite()) {
    if (++missing_ >= frames_) Reset();
    return a;
  }
  missing_ = 0;
  // One removal and one insertion a frame in each sorted component.
  const size_t n = static_cast<size_t>(frames_);
  const bool full = ring_.size() == n;
  const Eigen::Vector3f old = full ? ring_[next_] : Eigen::Vector3f::Zero();
  if (full) {
    ring_[next_] = a.lateral;
    next_ = (next_ + 1) % n;
  } else {
    ring_.push_back(a.lateral);
  }
  Eigen::Vector3f m;
  for (int c = 0; c < 3; ++c) {
    std::vector<float>& v = sorted_[c];
    if (full) v.erase(std::lower_bound(v.begin(), v.end(), old[c]));
    v.insert(std::upper_bound(v.begin(), v.end(), a.lateral[c]), a.lateral[c]);
    m[c] = v[v.size() / 2];
  }
  m -= m.dot(a.up) * a.up;
  BodyAxes out = a;
  if (m.norm() > 1e-3f) out.lateral = m.normalized();
  return out;
}

ArmFeatures ComputeArm(const kinect::Skeleton& s, Side side, const ArmFeatureOptions& opt) {
  const bool left = side == Side::kLeft;
  const int shoulder = left ? Joint::kShoulderLeft : Joint::kShoulderRight;
  const int elbow = left ? Joint::kElbowLeft : Joint::kElbowRight;
  const int hand = left ? Joint::kHandLeft : Joint::kHandRight;
  const int hip = left ? Joint::kHipLeft : Joint::kHipRight;
  ArmFeatures f;
  for (int j : {shoulder, elbow, hand, hip, static_cast<int>(Joint::kNeck)})
    if (!s.Usable(j, opt.min_tracking)) return f;
  f.elbow_angle = JointAngle(s.joint[shoulder], s.joint[elbow], s.joint[hand]);
  if (!std::isfinite(f.elbow_angle)) return f;  // degenerate arm (two joints at one point)
  f.neck_hand = (s.joint[Joint::kNeck] - s.joint[hand]).cast<double>().norm();
  if (opt.normalize_wave_distance) {
    const float arm =
        (s.joint[shoulder] - s.joint[elbow]).norm() + (s.joint[elbow] - s.joint[hand]).norm();
    if (!(arm > 1e-3f)) return f;
    f.neck_hand /= arm;
  }
  f.hip_hand = (s.joint[hip] - s.joint[hand]).norm();
  f.hand = s.joint[hand];
  f.elbow = s.joint[elbow];
  f.shoulder = s.joint[shoulder];
  f.valid = true;
  return f;
}

int8_t FaceFeatureSampler::Quantize(float delta) const {
  if (std::fabs(delta) < threshold_) return 0;
  return delta > 0 ? 1 : -1;
}

FaceFeatureSampler::Sample FaceFeatureSampler::Push(const kinect::FaceAngles& face) {
  Sample out;
  const bool sampled = (count_++ % every_) == 0;
  if (!face.tracked || !std::isfinite(face.pitch) || !std::isfinite(face.yaw) ||
      !std::isfinite(face.roll)) {
    have_prev_ = false;
    return out;
  }
  if (!sampled) return out;
  if (have_prev_) {
    out.valid = true;
    out.pitch = Quantize(face.pitch - prev_.pitch);
    out.roll = Quantize(face.roll - prev_.roll);
    out.yaw = Quantize(face.yaw - prev_.yaw);
  }
  prev_ = face;
  have_prev_ = true;
  return out;
}

}  // namespace deixis::features
