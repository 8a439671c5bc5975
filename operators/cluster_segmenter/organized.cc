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
  kNone = 0,         // no measurement
  kContext = 1,      // measured, not to be segmented (floor, outside the sphere): smoothing only
  kObject = 2,       // above the floor, in the sphere
  kFoot = 3,         // just above the floor: taken only by growth, and only if its normal says so
  kCrease = 0x10,    // flag: on a crease
  kDirShift = 5,     // bits 5-6: which of kDirs found it (the crease runs across that direction)
  kExtended = 0x80,  // flag: a crease line's continuation (extend_px), not found itself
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
  auto at = [&](int x, int y) -> const Eigen::Vector3f& {
    return grid[static_cast<size_t>(y + v0) * width + (x + u0)];
  };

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
  // The mean of the measured points in the box of half-width r around (x, y), clipped to the
  // window.
  auto mean = [&](int x, int y, int r, Eigen::Vector3f* m) {
    const int xa = std::max(0, x - r), xb = std::min(W, x + r + 1), ya = std::max(0, y - r),
              yb = std::min(H, y + r + 1);
    const double *a = cell(xa, ya), *b = cell(xb, ya), *c = cell(xa, yb), *d = cell(xb, yb);
    const double cnt = d[3] - b[3] - c[3] + a[3];
    if (cnt < 1) return false;
    *m = Eigen::Vector3f(static_cast<float>((d[0] - b[0] - c[0] + a[0]) / cnt),
                         static_cast<float>((d[1] - b[1] - c[1] + a[1]) / cnt),
                         static_cast<float>((d[2] - b[2] - c[2] + a[2]) / cnt));
    return true;
  };
  auto jump = [&](float z) { return opt.jump_abs_m + opt.jump_rel * z * z; };
  auto radius = [&](float scale, float z) {
    return std::clamp(static_cast<int>(std::lround(scale * opt.focal_px / z)), 1,
                      opt.max_window_px);
  };
  auto state = [&](int x, int y) { return s->state[static_cast<size_t>(y) * W + x]; };
  // The depth noise at a window pixel (one deviation, metres), averaged frames included.
  auto noise = [&](int x, int y) {
    const float z = at(x, y).z();
    float sigma = opt.noise_m * z * z;
    if (opt.frames) {
      const uint8_t f = opt.frames[static_cast<size_t>(y + v0) * width + (x + u0)];
      if (f > 1) sigma /= std::sqrt(static_cast<float>(f));
    }
    return sigma;
  };
  // Coarse sampling: the normals' window spans so few pixels that it blends neighbouring objects
  // (a Kinect v2 beyond about 1.1 m at 1 cm). There the valley cue, the creases' continuation
  // and creases that growth cannot cross (2b-4) apply; finer grids are left to the normals.
  auto coarse = [&](float z) { return radius(opt.normal_scale_m, z) <= opt.coarse_px; };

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
      if (!mean(x - r, y, r, &l) || !mean(x + r, y, r, &rr) || !mean(x, y - r, r, &t) ||
          !mean(x, y + r, r, &b))
        continue;
      Eigen::Vector3f nn = (rr - l).cross(b - t);
      const float len = nn.norm();
      if (!(len > 1e-12f)) continue;
      nn /= len;
      if (nn.dot(p) > 0) nn = -nn;
      s->normal[static_cast<size_t>(y) * W + x] = nn;
    }

  // Integral image of the inverse depth w = 1/z (w, count): a plane's w is linear in the pixel
  // coordinates, so a box mean of w is exact on any plane, at any slant.
  s->inverse.assign(static_cast<size_t>(W + 1) * (H + 1) * 2, 0.0);
  double* J = s->inverse.data();
  auto wcell = [&](int x, int y) { return J + (static_cast<size_t>(y) * (W + 1) + x) * 2; };
  for (int y = 0; y < H; ++y) {
    double row[2] = {0, 0};
    for (int x = 0; x < W; ++x) {
      if (state(x, y) == kObject || state(x, y) == kFoot) row[0] += 1.0 / at(x, y).z(), row[1] += 1;
      const double* up = wcell(x + 1, y);
      double* c = wcell(x + 1, y + 1);
      c[0] = up[0] + row[0], c[1] = up[1] + row[1];
    }
  }
  auto wmean = [&](int x, int y, double* w) {  // 3x3, clipped to the window
    const int xa = std::max(0, x - 1), xb = std::min(W, x + 2), ya = std::max(0, y - 1),
              yb = std::min(H, y + 2);
    const double *a = wcell(xa, ya), *b = wcell(xb, ya), *c = wcell(xa, yb), *d = wcell(xb, yb);
    const double cnt = d[1] - b[1] - c[1] + a[1];
    if (cnt < 1) return false;
    *w = (d[0] - b[0] - c[0] + a[0]) / cnt;
    return true;
  };
  const float tan_half = std::tan(opt.concave_deg * static_cast<float>(M_PI) / 360.0f);
  const float tan_concave = std::tan(opt.concave_deg * static_cast<float>(M_PI) / 180.0f);

  // 2b. Creases: pixels a and b on either side of (x, y) whose normals face each other (concave),
  // or turn so far that the surface folds back on itself (the rim of a cup or a bowl).
  const float cos_concave = std::cos(opt.concave_deg * static_cast<float>(M_PI) / 180.0f);
  const float cos_fold = std::cos(opt.fold_deg * static_cast<float>(M_PI) / 180.0f);
  static constexpr int kDirs[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  // The valley cue: (x, y) lies behind the chord between a and b, c pixels on either side along d,
  // by more than a concave_deg bend at that scale would put it and more than the noise could.
  // From the inverse depth: w(a) + w(b) - 2 w(x) is 0 on any plane, < 0 on a convex surface (a
  // box's edge, a can's front) and > 0 where two surfaces meet concavely or one occludes another;
  // times z²/2 it is how far (metres) x lies behind the chord. Needs no normals, so it holds where
  // the normals' windows blend two surfaces (the top of the gap between two cans).
  auto valley = [&](int x, int y, const int* d) {
    const float z = at(x, y).z();
    const int c = std::max(2, radius(opt.crease_scale_m, z));
    const int xa = x - c * d[0], ya = y - c * d[1], xb = x + c * d[0], yb = y + c * d[1];
    if (xa < 0 || xb < 0 || xa >= W || xb >= W || ya < 0 || yb < 0 || ya >= H || yb >= H)
      return false;
    double wa, wb, wx = 0;
    if (!wmean(xa, ya, &wa) || !wmean(xb, yb, &wb)) return false;
    // At x itself, the mean runs along the crease only (across it, it would fill the valley in).
    int nx = 0;
    for (int k = -1; k <= 1; ++k) {
      const int px = x - k * d[1], py = y + k * d[0];
      if (px < 0 || py < 0 || px >= W || py >= H) continue;
      const uint8_t st = state(px, py) & 0x0f;
      if (st != kObject && st != kFoot) continue;
      wx += 1.0 / at(px, py).z(), ++nx;
    }
    wx /= nx;  // (x, y) itself is an object pixel
    const float behind = static_cast<float>((wa + wb - 2 * wx) * 0.5) * z * z;
    const float sigma = noise(x, y) * 0.62f;  // sqrt(2/9 + 4/3) / 2 of a pixel's noise
    if (!(behind > opt.valley_sigmas * sigma)) return false;
    // The bend, in 3D: x's distance h from the chord a-b against half the chord (2h / |ab| is
    // tan of half the bend for a symmetric V). Measured across the surface, not along the ray, so
    // a concave surface seen at a grazing angle (the inside of a cup) is not taken for a crease.
    const Eigen::Vector3f& qa = at(xa, ya);
    const Eigen::Vector3f& qb = at(xb, yb);
    if (!Measured(qa) || !Measured(qb)) return false;
    const Eigen::Vector3f pa = qa * static_cast<float>(1.0 / (wa * qa.z())),
                          pb = qb * static_cast<float>(1.0 / (wb * qb.z()));
    const Eigen::Vector3f px = at(x, y) * static_cast<float>(1.0 / (wx * z));
    const Eigen::Vector3f ab = pb - pa;
    const float ab2 = ab.squaredNorm();
    if (!(ab2 > 0)) return false;
    const float h = (px - pa).cross(ab).norm() / std::sqrt(ab2);
    return 2 * h > tan_half * std::sqrt(ab2);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (state(x, y) != kObject) continue;
      const Eigen::Vector3f& p = at(x, y);
      const int c = radius(opt.crease_scale_m, p.z());
      // The normals' own noise there (the difference of two means of (2r+1)² pixels, 2r pixels
      // apart): where three deviations of it reach concave_deg, their crease test would find
      // noise, and only the valley cue (which knows the noise) is asked.
      const int rn = radius(opt.normal_scale_m, p.z());
      const float pixel_noise = noise(x, y);
      const float normal_noise = 1.414f * pixel_noise / static_cast<float>(2 * rn + 1) /
                                 (2.0f * rn * p.z() / opt.focal_px);
      const bool normals_tell = 3 * normal_noise < tan_concave;
      for (int k = 0; k < 4; ++k) {
        const int* d = kDirs[k];
        const uint8_t mark = static_cast<uint8_t>(kCrease | (k << kDirShift));
        const int xa = x - c * d[0], ya = y - c * d[1], xb = x + c * d[0], yb = y + c * d[1];
        const bool inside =
            !(xa < 0 || xb < 0 || xa >= W || xb >= W || ya < 0 || yb < 0 || ya >= H || yb >= H);
        const bool have_normals = inside && normals_tell &&
                                  std::isfinite(s->normal[static_cast<size_t>(ya) * W + xa].x()) &&
                                  std::isfinite(s->normal[static_cast<size_t>(yb) * W + xb].x());
        if (coarse(p.z()) && valley(x, y, d)) {
          s->state[static_cast<size_t>(y) * W + x] |= mark;
          break;
        }
        if (!have_normals) continue;
        const Eigen::Vector3f& na = s->normal[static_cast<size_t>(ya) * W + xa];
        const Eigen::Vector3f& nb = s->normal[static_cast<size_t>(yb) * W + xb];
        const float cos_ab = na.dot(nb);
        if (cos_ab >= cos_concave) continue;
        if (cos_ab < cos_fold || (na - nb).dot(at(xa, ya) - at(xb, yb)) < 0) {
          s->state[static_cast<size_t>(y) * W + x] |= mark;
          break;
        }
      }
    }
  // 2c. A crease line runs on for extend_px along itself: where it nearly reaches the silhouette
  // (the tops of two touching cans, seen from above at a low resolution, form one flat strip of
  // one or two rows with no crease at all), the gap would join the two objects.
  if (opt.extend_px > 0)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const uint8_t st = state(x, y);
        if (!(st & kCrease) || (st & kExtended) || !coarse(at(x, y).z())) continue;
        const int* d = kDirs[(st >> kDirShift) & 3];
        for (int sign : {-1, 1}) {
          // Only at the end of a line (a crease behind it): a lone crease pixel is noise.
          const int bx = x + sign * d[1], by = y - sign * d[0];
          if (bx < 0 || by < 0 || bx >= W || by >= H || !(state(bx, by) & kCrease)) continue;
          for (int step = 1; step <= opt.extend_px; ++step) {
            const int qx = x - sign * step * d[1], qy = y + sign * step * d[0];
            if (qx < 0 || qy < 0 || qx >= W || qy >= H) break;
            uint8_t& q = s->state[static_cast<size_t>(qy) * W + qx];
            if ((q & 0x0f) != kObject || (q & kCrease)) break;
            q |= kCrease | kExtended;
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
    if (root == static_cast<int>(i) && s->area[i] >= opt.min_region_m2 &&
        s->size[i] >= opt.min_region_px)
      s->size[i] = -(++regions);  // label as a negative
  }
  for (size_t i = 0; i < n; ++i) {
    if (!seed(i)) continue;
    const int v = root_label[find(static_cast<int>(i))];
    if (v < 0) s->label[i] = -v - 1;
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
  // Seeded region growing (Adams & Bischof, 1994): the unlabelled pixel that continues a region
  // best, by the smallest depth step, is taken first. So a strip of the box beside a can goes to
  // the box along its own surface, not to the can across the 3 cm step where the can stands in
  // front.
  auto& heap = s->heap;
  heap.clear();
  // A region takes the pixels of a crease it reaches but grows out of them only along the crease:
  // never across it to what lies beyond (the flat strip of two cans' tops).
  auto offer = [&](int i) {
    const int x = i % W, y = i / W;
    const bool on_crease = (s->state[static_cast<size_t>(i)] & kCrease) && coarse(at(x, y).z());
    const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[0] >= W || q[1] < 0 || q[1] >= H) continue;
      if (!may_take(q[0], q[1]) || !continuous(x, y, q[0], q[1])) continue;
      const int j = q[1] * W + q[0];
      if (on_crease && !(s->state[static_cast<size_t>(j)] & kCrease)) continue;
      // The step from the depth the region's surface predicts there: extrapolated from i and the
      // pixel behind it when that one is the region's too (so a valley's far slope is not taken
      // as a continuation), else i's own depth.
      const int bx = 2 * x - q[0], by = 2 * y - q[1];
      const int l = s->label[static_cast<size_t>(i)];
      float predicted = at(x, y).z();
      if (bx >= 0 && by >= 0 && bx < W && by < H && s->label[static_cast<size_t>(by) * W + bx] == l)
        predicted = 2 * predicted - at(bx, by).z();
      heap.push_back({std::fabs(predicted - at(q[0], q[1]).z()), j, l});
      std::push_heap(heap.begin(), heap.end());
    }
  };
  for (size_t i = 0; i < n; ++i)
    if (s->label[i] >= 0) offer(static_cast<int>(i));
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const OrganizedScratch::Step st = heap.back();
    heap.pop_back();
    if (s->label[static_cast<size_t>(st.pixel)] >= 0) continue;
    s->label[static_cast<size_t>(st.pixel)] = st.label;
    offer(st.pixel);
  }

  // The clusters, in the grid's indices (ascending: the window is walked row by row).
  std::vector<std::vector<int>> out(static_cast<size_t>(regions));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int l = s->label[static_cast<size_t>(y) * W + x];
      if (l >= 0) out[static_cast<size_t>(l)].push_back((y + v0) * width + (x + u0));
    }
  for (auto& c : out)
    if (static_cast<int>(c.size()) >= opt.min_points &&
        static_cast<int>(c.size()) <= opt.max_points)
      clusters->push_back(std::move(c));
  std::stable_sort(clusters->begin(), clusters->end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
}

}  // namespace deixis::seg
