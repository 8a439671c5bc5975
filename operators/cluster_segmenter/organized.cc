#include "operators/cluster_segmenter/organized.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace deixis::seg {
namespace {

// Per window pixel, in OrganizedScratch::state.
enum : uint8_t {
  kNone = 0,       // no measurement
  kContext = 1,    // measured, not to be segmented (floor, outside the sphere): smoothing only
  kObject = 2,     // above the floor, in the sphere
  kFoot = 3,       // just above the floor: taken only by growth, and only if its normal says so
  kCrease = 0x10,  // flag: on a crease
};

inline bool Measured(const Eigen::Vector3f& p) { return std::isfinite(p.z()) && p.z() > 0; }

}  // namespace

void OrganizedClusters(const Eigen::Vector3f* grid, int width, int height, const Plane& floor,
                       const OrganizedOptions& opt, OrganizedScratch* s,
                       std::vector<std::vector<int>>* clusters) {
  clusters->clear();
  const float r2 = opt.radius_m * opt.radius_m;
  auto classify = [&](const Eigen::Vector3f& p) -> uint8_t {
    if (!Measured(p)) return kNone;
    if (opt.target && (p - *opt.target).squaredNorm() > r2) return kContext;
    const float d = floor.Distance(p);
    if (d > opt.min_height_m) return kObject;
    if (d > 0.3f * opt.min_height_m) return kFoot;
    return kContext;
  };
  // The window: the candidates' bounding box, widened by what the windows reach.
  int u0 = width, u1 = -1, v0 = height, v1 = -1;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      if (classify(grid[static_cast<size_t>(v) * width + u]) == kObject) {
        u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
      }
  if (u1 < 0) return;
  const int margin = 2 * opt.max_window_px + 1;
  u0 = std::max(0, u0 - margin), v0 = std::max(0, v0 - margin);
  u1 = std::min(width - 1, u1 + margin), v1 = std::min(height - 1, v1 + margin);
  const int W = u1 - u0 + 1, H = v1 - v0 + 1;
  const size_t n = static_cast<size_t>(W) * H;
  s->u0 = u0, s->v0 = v0, s->width = W, s->height = H;
  auto at = [&](int x, int y) -> const Eigen::Vector3f& { return grid[static_cast<size_t>(y + v0) * width + (x + u0)]; };

  s->state.assign(n, kNone);
  s->integral.assign(static_cast<size_t>(W + 1) * (H + 1) * 4, 0.0);
  // Integral image of the measured points (x, y, z, count).
  double* I = s->integral.data();
  auto cell = [&](int x, int y) { return I + (static_cast<size_t>(y) * (W + 1) + x) * 4; };
  for (int y = 0; y < H; ++y) {
    double row[4] = {0, 0, 0, 0};
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector3f& p = at(x, y);
      const uint8_t st = classify(p);
      s->state[static_cast<size_t>(y) * W + x] = st;
      if (st != kNone) row[0] += p.x(), row[1] += p.y(), row[2] += p.z(), row[3] += 1;
      const double* up = cell(x + 1, y);
      double* c = cell(x + 1, y + 1);
      for (int k = 0; k < 4; ++k) c[k] = up[k] + row[k];
    }
  }
  // The mean of the measured points in the box of half-width r around (x, y), clipped to the window.
  auto mean = [&](int x, int y, int r, Eigen::Vector3f* m) {
    const int xa = std::max(0, x - r), xb = std::min(W, x + r + 1), ya = std::max(0, y - r), yb = std::min(H, y + r + 1);
    const double *a = cell(xa, ya), *b = cell(xb, ya), *c = cell(xa, yb), *d = cell(xb, yb);
    const double cnt = d[3] - b[3] - c[3] + a[3];
    if (cnt < 1) return false;
    *m = Eigen::Vector3f(static_cast<float>((d[0] - b[0] - c[0] + a[0]) / cnt), static_cast<float>((d[1] - b[1] - c[1] + a[1]) / cnt),
                         static_cast<float>((d[2] - b[2] - c[2] + a[2]) / cnt));
    return true;
  };
  auto jump = [&](float z) { return opt.jump_abs_m + opt.jump_rel * z * z; };
  auto radius = [&](float scale, float z) {
    return std::clamp(static_cast<int>(std::lround(scale * opt.focal_px / z)), 1, opt.max_window_px);
  };
  auto state = [&](int x, int y) { return s->state[static_cast<size_t>(y) * W + x]; };

  // 1. Normals (NaN where there is none), facing the sensor.
  s->normal.assign(n, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const uint8_t st = state(x, y);
      if (st != kObject && st != kFoot) continue;
      const Eigen::Vector3f& p = at(x, y);
      const int r = radius(opt.normal_scale_m, p.z());
      if (x - r < 0 || x + r >= W || y - r < 0 || y + r >= H) continue;
      // The four ends must lie on the same surface as the centre.
      const float lim = jump(p.z()) * static_cast<float>(r);
      const int ends[4][2] = {{x - r, y}, {x + r, y}, {x, y - r}, {x, y + r}};
      bool ok = true;
      for (const auto& e : ends) {
        const Eigen::Vector3f& q = at(e[0], e[1]);
        if (state(e[0], e[1]) == kNone || std::fabs(q.z() - p.z()) > lim) ok = false;
      }
      if (!ok) continue;
      Eigen::Vector3f l, rr, t, b;
      if (!mean(x - r, y, r, &l) || !mean(x + r, y, r, &rr) || !mean(x, y - r, r, &t) || !mean(x, y + r, r, &b)) continue;
      Eigen::Vector3f nn = (rr - l).cross(b - t);
      const float len = nn.norm();
      if (!(len > 1e-12f)) continue;
      nn /= len;
      if (nn.dot(p) > 0) nn = -nn;
      s->normal[static_cast<size_t>(y) * W + x] = nn;
    }

  // 2b. Creases: pixels a and b on either side of (x, y) whose normals face each other (concave),
  // or turn so far that the surface folds back on itself (the rim of a cup or a bowl).
  const float cos_concave = std::cos(opt.concave_deg * static_cast<float>(M_PI) / 180.0f);
  const float cos_fold = std::cos(opt.fold_deg * static_cast<float>(M_PI) / 180.0f);
  static constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (state(x, y) != kObject) continue;
      const Eigen::Vector3f& p = at(x, y);
      const int c = radius(opt.crease_scale_m, p.z());
      for (const auto& d : kDirs) {
        const int xa = x - c * d[0], ya = y - c * d[1], xb = x + c * d[0], yb = y + c * d[1];
        if (xa < 0 || xb < 0 || xa >= W || xb >= W || ya < 0 || yb < 0 || ya >= H || yb >= H) continue;
        const Eigen::Vector3f& na = s->normal[static_cast<size_t>(ya) * W + xa];
        const Eigen::Vector3f& nb = s->normal[static_cast<size_t>(yb) * W + xb];
        if (!std::isfinite(na.x()) || !std::isfinite(nb.x())) continue;
        const float cos_ab = na.dot(nb);
        if (cos_ab >= cos_concave) continue;
        if (cos_ab < cos_fold || (na - nb).dot(at(xa, ya) - at(xb, yb)) < 0) {
          s->state[static_cast<size_t>(y) * W + x] |= kCrease;
          break;
        }
      }
    }

  // 3. Regions: union-find over the object pixels that are no crease, across continuous depth.
  // (Pixels: four-connected neighbours.)
  s->parent.resize(n);
  std::iota(s->parent.begin(), s->parent.end(), 0);
  auto find = [&](int i) {
    while (s->parent[i] != i) i = s->parent[i] = s->parent[s->parent[i]];
    return i;
  };
  auto continuous = [&](int x0, int y0, int x1, int y1) {
    const float za = at(x0, y0).z(), zb = at(x1, y1).z();
    return std::fabs(za - zb) <= jump(std::min(za, zb));
  };
  // A pixel without a normal (at a silhouette, next to a hole) cannot tell a crease: like a crease
  // pixel it only joins a region by growth (4).
  auto seed = [&](size_t i) { return s->state[i] == kObject && std::isfinite(s->normal[i].x()); };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int i = y * W + x;
      if (!seed(i)) continue;
      if (x + 1 < W && seed(i + 1) && continuous(x, y, x + 1, y)) s->parent[find(i + 1)] = find(i);
      if (y + 1 < H && seed(i + W) && continuous(x, y, x, y + 1)) s->parent[find(i + W)] = find(i);
    }
  // Each region's surface area seen by the sensor: a pixel at depth z covers (z / f)².
  s->area.assign(n, 0.0f);
  const float inv_f2 = 1.0f / (opt.focal_px * opt.focal_px);
  for (size_t i = 0; i < n; ++i)
    if (seed(i)) {
      const float z = grid[static_cast<size_t>(i / W + v0) * width + (i % W + u0)].z();
      s->area[static_cast<size_t>(find(static_cast<int>(i)))] += z * z * inv_f2;
    }
  s->size.assign(n, 0);
  for (size_t i = 0; i < n; ++i)
    if (seed(i)) ++s->size[static_cast<size_t>(find(static_cast<int>(i)))];

  // 4. Grow the regions large enough to count, all at once, into creases, small regions and feet.
  s->label.assign(n, -1);
  s->queue.clear();
  int regions = 0;
  std::vector<int>& root_label = s->size;  // reused: a root's size, then its label (negative)
  for (size_t i = 0; i < n; ++i) {
    if (!seed(i)) continue;
    const int root = find(static_cast<int>(i));
    if (root == static_cast<int>(i) && s->area[i] >= opt.min_region_m2 && s->size[i] >= opt.min_region_px) s->size[i] = -(++regions);  // label as a negative
  }
  for (size_t i = 0; i < n; ++i) {
    if (!seed(i)) continue;
    const int v = root_label[find(static_cast<int>(i))];
    if (v < 0) {
      s->label[i] = -v - 1;
      s->queue.push_back(static_cast<int>(i));
    }
  }
  const float cos_foot = std::cos(opt.foot_normal_deg * static_cast<float>(M_PI) / 180.0f);
  auto may_take = [&](int x, int y) {
    const size_t i = static_cast<size_t>(y) * W + x;
    if (s->label[i] >= 0) return false;
    const uint8_t st = s->state[i] & 0x0f;
    if (st == kObject) return true;
    if (st != kFoot) return false;
    const Eigen::Vector3f& nn = s->normal[i];
    return std::isfinite(nn.x()) && std::fabs(nn.dot(floor.n)) < cos_foot;
  };
  for (size_t head = 0; head < s->queue.size(); ++head) {
    const int i = s->queue[head], x = i % W, y = i / W;
    const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[0] >= W || q[1] < 0 || q[1] >= H) continue;
      if (!may_take(q[0], q[1]) || !continuous(x, y, q[0], q[1])) continue;
      const int j = q[1] * W + q[0];
      s->label[j] = s->label[i];
      s->queue.push_back(j);
    }
  }

  // The clusters, in the grid's indices (ascending: the window is walked row by row).
  std::vector<std::vector<int>> out(static_cast<size_t>(regions));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int l = s->label[static_cast<size_t>(y) * W + x];
      if (l >= 0) out[static_cast<size_t>(l)].push_back((y + v0) * width + (x + u0));
    }
  for (auto& c : out)
    if (static_cast<int>(c.size()) >= opt.min_points && static_cast<int>(c.size()) <= opt.max_points)
      clusters->push_back(std::move(c));
  std::stable_sort(clusters->begin(), clusters->end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
}

}  // namespace deixis::seg
