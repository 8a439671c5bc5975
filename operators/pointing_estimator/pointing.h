// The pointed floor location of paper 2.1.4 (eq. 9), as plain logic.
#pragma once

#include <Eigen/Core>
#include <deque>
#include <optional>

#include "operators/geometry/geometry.h"

namespace deixis::pointing {

enum class Status { kOk, kParallelToFloor, kPointsUpward, kNoFloor };

struct Target {
  Status status = Status::kNoFloor;
  Eigen::Vector3f hand{0, 0, 0}, direction{0, 0, 0}, point{0, 0, 0};
};

// Eq. 9: P_p = H + ((P_f − H)·N_f / (EH·N_f)) EH, with EH = H − E the elbow→hand vector, then moved
// back by `backward_m` along the ray's projection on the floor (users point beyond the object,
// paper 2.1.4). A ray within `min_angle_deg` of parallel to the floor, or pointing up, or hitting
// the floor behind the hand, yields no point and says why.
Target Intersect(const Eigen::Vector3f& elbow, const Eigen::Vector3f& hand, const seg::Plane& floor,
                 float backward_m, float min_angle_deg = 2.0f);

// The arm joints of the last `n` frames of the gesture, averaged (paper: ten frames).
class ArmAverager {
 public:
  explicit ArmAverager(size_t n = 10) : n_(n) {}
  void Push(const Eigen::Vector3f& elbow, const Eigen::Vector3f& hand);
  void Clear() { frames_.clear(); }
  size_t size() const { return frames_.size(); }
  Eigen::Vector3f elbow() const;
  Eigen::Vector3f hand() const;

 private:
  size_t n_;
  std::deque<std::pair<Eigen::Vector3f, Eigen::Vector3f>> frames_;
};

}  // namespace deixis::pointing
