#include "operators/cluster_segmenter/synthetic_scene.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace deixis::seg {

Box BoxOnFloor(float x, float z, float sx, float sz, float h, float floor_height) {
  return {{x - sx / 2, -floor_height, z - sz / 2}, {x + sx / 2, -floor_height + h, z + sz / 2}};
}

std::vector<uint16_t> RenderBoxes(int width, int height, const Intrinsics& k, float floor_height,
                                  const std::vector<Box>& boxes, float tilt_deg) {
  std::vector<uint16_t> depth(static_cast<size_t>(width) * height, 0);
  const Eigen::Vector3f n =
      Eigen::AngleAxisf(tilt_deg * static_cast<float>(M_PI) / 180, Eigen::Vector3f::UnitX()) * Eigen::Vector3f::UnitY();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f d((u - k.cx) / k.fx, (k.cy - v) / k.fy, 1.0f);
      float best = std::numeric_limits<float>::infinity();
      const float dn = d.dot(n);
      if (dn < 0) best = -floor_height / dn;  // n·(t d) + floor_height = 0
      for (const Box& b : boxes) {
        float t0 = 0, t1 = best;
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          if (std::fabs(d[a]) < 1e-9f) {
            hit = b.lo[a] <= 0 && 0 <= b.hi[a];
            continue;
          }
          float ta = b.lo[a] / d[a], tb = b.hi[a] / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          hit = t0 <= t1;
        }
        if (hit && t0 > 0 && t0 < best) best = t0;
      }
      if (std::isfinite(best) && best * d.z() < 8.0f)
        depth[static_cast<size_t>(v) * width + u] = static_cast<uint16_t>(std::lround(best * d.z() * 1000));
    }
  return depth;
}

}  // namespace deixis::seg
