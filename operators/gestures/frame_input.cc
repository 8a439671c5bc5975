#include "operators/gestures/frame_input.h"

#include <cmath>

namespace deixis::gestures {

void HeadAngles(const kinect::Skeleton& s, bool* valid, float* pitch, float* tilt) {
  *valid = s.Usable(kinect::kHead) && s.Usable(kinect::kNeck);
  if (!*valid) return;
  const Eigen::Vector3f d = s.joint[kinect::kHead] - s.joint[kinect::kNeck];
  if (!(d.y() > 0.02f)) {
    *valid = false;
    return;
  }
  constexpr float kDeg = 180.0f / static_cast<float>(M_PI);
  *pitch = std::atan2(d.z(), d.y()) * kDeg;
  *tilt = std::atan2(d.x(), d.y()) * kDeg;
}

}  // namespace deixis::gestures
