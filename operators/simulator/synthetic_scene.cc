#include "operators/simulator/synthetic_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::seg {

Box BoxOnFloor(float x, float z, float sx, float sz, float h, float floor_height) {
  return {{x - sx / 2, -floor_height, z - sz / 2}, {x + sx / 2, -floor_height + h, z + sz / 2}};
}

Cylinder CylinderOnFloor(float x, float z, float r, float h, float floor_height) {
  return {x, z, r, -floor_height, -floor_height + h};
}

float NearNormal(uint64_t* state) {
  uint64_t& x = *state;
  x ^= x << 13;
  x ^= x >> 7;
  x ^= x << 17;
  const float n =
      (static_cast<float>(x & 0xFFFF) + static_cast<float>((x >> 16) & 0xFFFF) +
       static_cast<float>((x >> 32) & 0xFFFF) + static_cast<float>((x >> 48) & 0xFFFF)) /
          65535.0f -
      2.0f;
  return n * 1.732f;
}

void AddKinectV2Noise(std::vector<uint16_t>* depth, uint64_t* state) {
  for (uint16_t& d : *depth) {
    if (d == 0) continue;
    const float z = d * 0.001f;
    const float sigma_mm = 1.5f * z * z;
    d = static_cast<uint16_t>(std::max(1.0f, std::round(d + NearNormal(state) * sigma_mm)));
  }
}

std::vector<uint16_t> RenderBoxes(int width, int height, const Intrinsics& k, float floor_height,
                                  const std::vector<Box>& boxes, float tilt_deg,
                                  const std::vector<Cylinder>& cylinders) {
  std::vector<uint16_t> depth(static_cast<size_t>(width) * height, 0);
  const Eigen::Vector3f n =
      Eigen::AngleAxisf(tilt_deg * static_cast<float>(M_PI) / 180, Eigen::Vector3f::UnitX()) *
      Eigen::Vector3f::UnitY();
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
      for (const Cylinder& c : cylinders) {
        // The mantle: |t (dx, dz) − (x, z)| = r, the nearer root, within [y0, y1].
        const float a = d.x() * d.x() + d.z() * d.z(), b = -2 * (d.x() * c.x + d.z() * c.z);
        const float cc = c.x * c.x + c.z * c.z - c.radius * c.radius, disc = b * b - 4 * a * cc;
        if (disc >= 0) {
          const float t = (-b - std::sqrt(disc)) / (2 * a), y = t * d.y();
          if (t > 0 && t < best && y >= c.y0 && y <= c.y1) best = t;
        }
        // The top.
        if (std::fabs(d.y()) > 1e-9f) {
          const float t = c.y1 / d.y(), px = t * d.x() - c.x, pz = t * d.z() - c.z;
          if (t > 0 && t < best && px * px + pz * pz <= c.radius * c.radius) best = t;
        }
      }
      if (std::isfinite(best) && best * d.z() < 8.0f)
        depth[static_cast<size_t>(v) * width + u] =
            static_cast<uint16_t>(std::lround(best * d.z() * 1000));
    }
  return depth;
}

}  // namespace deixis::seg
