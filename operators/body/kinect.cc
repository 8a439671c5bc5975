#include "operators/body/kinect.h"

#include <algorithm>
#include <cmath>

namespace deixis::kinect {

FaceAngles FaceAnglesFromQuaternion(float x, float y, float z, float w) {
  FaceAngles a;
  const double n = double(x) * x + double(y) * y + double(z) * z + double(w) * w;
  if (!(n > 1e-12) || !std::isfinite(n)) return a;  // all zeros: no face tracked
  constexpr double kDeg = 180.0 / M_PI;
  a.tracked = true;
  a.pitch =
      static_cast<float>(std::atan2(2.0 * (y * z + w * x), w * w - x * x - y * y + z * z) * kDeg);
  a.yaw = static_cast<float>(std::asin(std::clamp(2.0 * (w * y - x * z), -1.0, 1.0)) * kDeg);
  a.roll =
      static_cast<float>(std::atan2(2.0 * (x * y + w * z), w * w + x * x - y * y - z * z) * kDeg);
  return a;
}

}  // namespace deixis::kinect
