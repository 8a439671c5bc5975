#include "operators/pointing_estimator/pointing.h"

#include <cmath>

namespace deixis::pointing {

Target Intersect(const Eigen::Vector3f& elbow, const Eigen::Vector3f& hand, const seg::Plane& floor,
                 float backward_m, float min_angle_deg) {
  Target t;
  t.hand = hand;
  const Eigen::Vector3f eh = hand - elbow;
  const float len = eh.norm();
  if (!(len > 1e-4f) || !eh.allFinite()) {
    t.status = Status::kParallelToFloor;  // no direction at all
    return t;
  }
  t.direction = eh / len;
  const float denom = t.direction.dot(floor.n);  // < 0 when pointing down at the floor
  const float sin_min = std::sin(min_angle_deg * static_cast<float>(M_PI) / 180.0f);
  if (std::fabs(denom) < sin_min) {
    t.status = Status::kParallelToFloor;
    return t;
  }
  // P_f − H projected on N_f, with P_f any floor point: (P_f − H)·N = −(N·H + d).
  const float s = -floor.Distance(hand) / denom;
  if (denom > 0 || s <= 0) {
    t.status = Status::kPointsUpward;
    return t;
  }
  t.point = hand + s * t.direction;
  if (backward_m != 0) {
    Eigen::Vector3f along = t.direction - t.direction.dot(floor.n) * floor.n;  // on the floor
    if (along.norm() > 1e-6f) t.point -= backward_m * along.normalized();
  }
  t.status = Status::kOk;
  return t;
}

void ArmAverager::Push(const Eigen::Vector3f& elbow, const Eigen::Vector3f& hand) {
  frames_.emplace_back(elbow, hand);
  while (frames_.size() > n_) frames_.pop_front();
}

Eigen::Vector3f ArmAverager::elbow() const {
  Eigen::Vector3f s = Eigen::Vector3f::Zero();
  for (const auto& f : frames_) s += f.first;
  return frames_.empty() ? s : Eigen::Vector3f(s / static_cast<float>(frames_.size()));
}
Eigen::Vector3f ArmAverager::hand() const {
  Eigen::Vector3f s = Eigen::Vector3f::Zero();
  for (const auto& f : frames_) s += f.second;
  return frames_.empty() ? s : Eigen::Vector3f(s / static_cast<float>(frames_.size()));
}

}  // namespace deixis::pointing
