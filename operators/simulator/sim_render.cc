#include "operators/simulator/sim_render.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::sim {

using kinect::Joint;

namespace {

struct Capsule {
  Eigen::Vector3f a, b;
  float r;
};

// The nearest t > 0 where the ray t·d (from the sensor's origin) enters the capsule, or +inf:
// the swept sphere is a cylinder between the end points plus a sphere at each end.
float Hit(const Capsule& c, const Eigen::Vector3f& d) {
  const Eigen::Vector3f ba = c.b - c.a, oa = -c.a;
  const float baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa),
              oaoa = oa.dot(oa);
  const float dd = d.dot(d);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  if (baba > 1e-12f) {
    const float qa = baba * dd - bard * bard, qb = baba * rdoa - baoa * bard,
                qc = baba * oaoa - baoa * baoa - c.r * c.r * baba;
    const float h = qb * qb - qa * qc;
    if (h < 0) return kInf;
    if (qa > 1e-12f) {
      const float t = (-qb - std::sqrt(h)) / qa;
      const float y = baoa + t * bard;
      if (y > 0 && y < baba) return t > 0 ? t : kInf;
    }
    // An end cap: the sphere at whichever end the cylinder hit lies beyond.
    const float t_mid = qa > 1e-12f ? (-qb - std::sqrt(h)) / qa : 0;
    const Eigen::Vector3f oc = (baoa + t_mid * bard) <= 0 ? oa : Eigen::Vector3f(-c.b);
    const float sb = d.dot(oc), sc = oc.dot(oc) - c.r * c.r, sh = sb * sb - dd * sc;
    if (sh <= 0) return kInf;
    const float t = (-sb - std::sqrt(sh)) / dd;
    return t > 0 ? t : kInf;
  }
  const float sb = d.dot(oa), sc = oaoa - c.r * c.r, sh = sb * sb - dd * sc;
  if (sh <= 0) return kInf;
  const float t = (-sb - std::sqrt(sh)) / dd;
  return t > 0 ? t : kInf;
}

}  // namespace

int RenderBody(const std::array<Eigen::Vector3f, kinect::kJointCount>& j, float H,
               const seg::Intrinsics& k, int width, int height, std::vector<uint16_t>* depth_mm) {
  // Radii as fractions of the height (a slim adult: 1.72 m gives a 10 cm head, 4 cm upper arm).
  const std::vector<Capsule> body = {
      {j[Joint::kHead], j[Joint::kHead], 0.058f * H},
      {j[Joint::kNeck], j[Joint::kHead], 0.03f * H},
      {j[Joint::kSpineBase], j[Joint::kSpineShoulder], 0.075f * H},
      {j[Joint::kHipLeft], j[Joint::kShoulderLeft], 0.055f * H},
      {j[Joint::kHipRight], j[Joint::kShoulderRight], 0.055f * H},
      {j[Joint::kShoulderLeft], j[Joint::kElbowLeft], 0.025f * H},
      {j[Joint::kShoulderRight], j[Joint::kElbowRight], 0.025f * H},
      {j[Joint::kElbowLeft], j[Joint::kWristLeft], 0.02f * H},
      {j[Joint::kElbowRight], j[Joint::kWristRight], 0.02f * H},
      {j[Joint::kWristLeft], j[Joint::kHandTipLeft], 0.015f * H},
      {j[Joint::kWristRight], j[Joint::kHandTipRight], 0.015f * H},
      {j[Joint::kHipLeft], j[Joint::kKneeLeft], 0.042f * H},
      {j[Joint::kHipRight], j[Joint::kKneeRight], 0.042f * H},
      {j[Joint::kKneeLeft], j[Joint::kAnkleLeft], 0.03f * H},
      {j[Joint::kKneeRight], j[Joint::kAnkleRight], 0.03f * H},
      {j[Joint::kAnkleLeft], j[Joint::kFootLeft], 0.025f * H},
      {j[Joint::kAnkleRight], j[Joint::kFootRight], 0.025f * H},
  };
  int covered = 0;
  std::vector<uint8_t> mark(static_cast<size_t>(width) * height, 0);
  for (const Capsule& c : body) {
    // The pixels the capsule can cover: its end points' projections, widened by its radius.
    const float za = std::max(c.a.z() - c.r, 0.05f), zb = std::max(c.b.z() - c.r, 0.05f);
    auto u = [&](const Eigen::Vector3f& p, float z) { return k.cx + k.fx * p.x() / z; };
    auto v = [&](const Eigen::Vector3f& p, float z) { return k.cy - k.fy * p.y() / z; };
    const float pad = k.fx * c.r / std::min(za, zb) + 1;
    const int u0 = std::max(
        0, static_cast<int>(std::floor(
               std::min({u(c.a, za), u(c.b, zb), u(c.a, c.a.z() + c.r), u(c.b, c.b.z() + c.r)}) -
               pad)));
    const int u1 = std::min(
        width - 1,
        static_cast<int>(std::ceil(
            std::max({u(c.a, za), u(c.b, zb), u(c.a, c.a.z() + c.r), u(c.b, c.b.z() + c.r)}) +
            pad)));
    const int v0 = std::max(
        0, static_cast<int>(std::floor(
               std::min({v(c.a, za), v(c.b, zb), v(c.a, c.a.z() + c.r), v(c.b, c.b.z() + c.r)}) -
               pad)));
    const int v1 = std::min(
        height - 1,
        static_cast<int>(std::ceil(
            std::max({v(c.a, za), v(c.b, zb), v(c.a, c.a.z() + c.r), v(c.b, c.b.z() + c.r)}) +
            pad)));
    for (int y = v0; y <= v1; ++y)
      for (int x = u0; x <= u1; ++x) {
        const Eigen::Vector3f d((x - k.cx) / k.fx, (k.cy - y) / k.fy, 1.0f);  // z = t
        const float t = Hit(c, d);
        if (!std::isfinite(t) || t > 8.0f) continue;
        const size_t i = static_cast<size_t>(y) * width + x;
        const auto mm = static_cast<uint16_t>(std::lround(t * 1000));
        uint16_t& px = (*depth_mm)[i];
        if (px == 0 || mm < px) px = mm;
        if (!mark[i]) {
          mark[i] = 1;
          ++covered;
        }
      }
  }
  return covered;
}

}  // namespace deixis::sim
