#include "operators/geometry/geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace deixis::seg {

void DepthToPoints(const uint16_t* depth_mm, int width, int height, const Intrinsics& k, int stride,
                   uint16_t max_mm, Points* out) {
  out->clear();
  if (stride < 1) stride = 1;
  out->reserve(static_cast<size_t>(width / stride + 1) * static_cast<size_t>(height / stride + 1));
  const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
  for (int v = 0; v < height; v += stride) {
    const uint16_t* row = depth_mm + static_cast<size_t>(v) * width;
    const float yv = (k.cy - static_cast<float>(v)) * ify;
    for (int u = 0; u < width; u += stride) {
      const uint16_t d = row[u];
      if (d == 0 || d >= max_mm) continue;
      const float z = d * 0.001f;
      out->emplace_back((static_cast<float>(u) - k.cx) * ifx * z, yv * z, z);
    }
  }
}

std::optional<Plane> PlaneFromPoints(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                     const Eigen::Vector3f& c) {
  Eigen::Vector3f n = (b - a).cross(c - a);
  const float len = n.norm();
  if (!(len > 1e-6f)) return std::nullopt;
  n /= len;
  if (n.y() < 0) n = -n;
  return Plane{n, -n.dot(a)};
}

std::optional<Plane> FitLeastSquares(const Points& pts) {
  if (pts.size() < 3) return std::nullopt;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3f n = es.eigenvectors().col(0).cast<float>();
  if (n.y() < 0) n = -n;
  return Plane{n, -n.dot(mean.cast<float>())};
}

std::optional<PlaneFit> FitPlane(const Points& pts, const RansacOptions& opt, std::mt19937& rng) {
  const int n = static_cast<int>(pts.size());
  if (n < 3) return std::nullopt;
  const float cos_tilt = std::cos(opt.max_tilt_deg * static_cast<float>(M_PI) / 180.0f);
  const Eigen::Vector3f axis = opt.axis.normalized();
  std::uniform_int_distribution<int> pick(0, n - 1);
  // Score on a subsample when the cloud is large: the inlier ratio is what matters. Drawn at random
  // (from the caller's seeded generator): every (n / 20000)-th point of a regular cloud can fall on
  // one structure only (a cloud whose every 10th point was a table top gave the table, 10% of the
  // points, instead of the 90% floor).
  constexpr int kScored = 20000;
  std::vector<int> scored;
  if (n > kScored) {
    scored.resize(kScored);
    for (int& i : scored) i = pick(rng);
  }
  const int m = scored.empty() ? n : kScored;
  int best_count = -1, iterations = 0;
  Plane best;
  int needed = opt.max_iterations;
  for (int it = 0; it < needed && it < opt.max_iterations; ++it) {
    ++iterations;
    auto pl = PlaneFromPoints(pts[pick(rng)], pts[pick(rng)], pts[pick(rng)]);
    if (!pl) continue;
    if (std::fabs(pl->n.dot(axis)) < cos_tilt) continue;
    int count = 0;
    if (scored.empty())
      for (int i = 0; i < n; ++i) count += std::fabs(pl->Distance(pts[i])) <= opt.threshold_m;
    else
      for (int i : scored) count += std::fabs(pl->Distance(pts[i])) <= opt.threshold_m;
    if (count > best_count) {
      best_count = count;
      best = *pl;
      const double w = static_cast<double>(count) / m;
      const double p_good = std::max(1e-12, w * w * w);
      if (p_good >= 1.0) {
        needed = it + 1;
      } else {
        needed =
            static_cast<int>(std::ceil(std::log(1.0 - opt.confidence) / std::log(1.0 - p_good)));
      }
    }
  }
  if (best_count < 3) return std::nullopt;
  Points inl;
  for (const auto& p : pts)
    if (std::fabs(best.Distance(p)) <= opt.threshold_m) inl.push_back(p);
  // The least-squares plane of the inliers is the real one: a band of a tilted floor can pass the
  // tilt test by chance (a 15° plane crossing a 30° floor holds a strip of it), but its inliers,
  // refitted, show the true tilt.
  auto refined = FitLeastSquares(inl);
  if (!refined || std::fabs(refined->n.dot(axis)) < cos_tilt) return std::nullopt;
  best = *refined;
  int count = 0;
  for (const auto& p : pts) count += std::fabs(best.Distance(p)) <= opt.threshold_m;
  return PlaneFit{best, count, iterations};
}

void VoxelDownsample(const Points& pts, float voxel, Points* out) {
  out->clear();
  if (!(voxel > 0)) {
    *out = pts;
    return;
  }
  const float inv = 1.0f / voxel;
  std::vector<std::pair<uint64_t, int>> order(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& p = pts[i];
    constexpr int kOff = 1 << 20;
    order[i] = {
        (static_cast<uint64_t>(static_cast<int>(std::floor(p.x() * inv)) + kOff) << 42) |
            (static_cast<uint64_t>(static_cast<int>(std::floor(p.y() * inv)) + kOff) << 21) |
            static_cast<uint64_t>(static_cast<int>(std::floor(p.z() * inv)) + kOff),
        static_cast<int>(i)};
  }
  std::sort(order.begin(), order.end());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (j < order.size() && order[j].first == order[i].first)
      sum += pts[order[j++].second].cast<double>();
    out->push_back((sum / static_cast<double>(j - i)).cast<float>());
    i = j;
  }
}

void CropAboveFloor(const Points& pts, const Eigen::Vector3f& center, float radius,
                    const Plane& floor, float min_height, Points* out) {
  out->clear();
  const float r2 = radius * radius;
  for (const auto& p : pts)
    if ((p - center).squaredNorm() <= r2 && floor.Distance(p) > min_height) out->push_back(p);
}

namespace {

// Cells of the clustering grid, packed into one 64-bit key (21 bits per axis, offset to be
// positive).
uint64_t PackCell(int x, int y, int z) {
  constexpr int kOff = 1 << 20;
  return (static_cast<uint64_t>(x + kOff) << 42) | (static_cast<uint64_t>(y + kOff) << 21) |
         static_cast<uint64_t>(z + kOff);
}

// An open-addressing table from a cell to its range in the points sorted by cell: no allocation per
// cell (a hash map of vectors spent most of its time in malloc).
class CellTable {
 public:
  explicit CellTable(size_t cells) {
    size_t cap = 16;
    while (cap < 2 * cells) cap <<= 1;
    keys_.assign(cap, kEmpty);
    ranges_.resize(cap);
    mask_ = cap - 1;
  }
  struct Cell {
    uint32_t begin, end;
    // Points of the cell already in a cluster are swapped to its front: [begin, undone) are taken,
    // [undone, end) remain, so a cell is scanned only for what it still holds.
    uint32_t undone;
  };
  void Insert(uint64_t key, uint32_t begin, uint32_t end) {
    size_t i = Hash(key) & mask_;
    while (keys_[i] != kEmpty) i = (i + 1) & mask_;
    keys_[i] = key;
    ranges_[i] = {begin, end, begin};
  }
  Cell* Find(uint64_t key) {
    for (size_t i = Hash(key) & mask_;; i = (i + 1) & mask_) {
      if (keys_[i] == key) return &ranges_[i];
      if (keys_[i] == kEmpty) return nullptr;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  static size_t Hash(uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<size_t>(k);
  }
  std::vector<uint64_t> keys_;
  std::vector<Cell> ranges_;
  size_t mask_ = 0;
};

}  // namespace

std::vector<std::vector<int>> EuclideanClusters(const Points& pts, float tolerance, int min_size,
                                                int max_size) {
  const int n = static_cast<int>(pts.size());
  const float inv = 1.0f / tolerance, tol2 = tolerance * tolerance;
  std::vector<std::array<int, 3>> cell(n);
  std::vector<std::pair<uint64_t, int>> order(n);
  for (int i = 0; i < n; ++i) {
    cell[i] = {static_cast<int>(std::floor(pts[i].x() * inv)),
               static_cast<int>(std::floor(pts[i].y() * inv)),
               static_cast<int>(std::floor(pts[i].z() * inv))};
    order[i] = {PackCell(cell[i][0], cell[i][1], cell[i][2]), i};
  }
  std::sort(order.begin(), order.end());
  size_t cells = 0;
  for (int i = 0; i < n; ++i) cells += i == 0 || order[i].first != order[i - 1].first;
  CellTable table(cells);
  for (int i = 0; i < n;) {
    int j = i;
    while (j < n && order[j].first == order[i].first) ++j;
    table.Insert(order[i].first, static_cast<uint32_t>(i), static_cast<uint32_t>(j));
    i = j;
  }
  std::vector<char> done(pts.size(), 0);
  std::vector<uint32_t> where(n);  // position of each point in `order`
  for (int k = 0; k < n; ++k) where[order[k].second] = static_cast<uint32_t>(k);
  std::vector<CellTable::Cell*> home(n);
  for (int i = 0; i < n; ++i) home[i] = table.Find(PackCell(cell[i][0], cell[i][1], cell[i][2]));
  std::vector<std::vector<int>> out;
  std::vector<int> queue;
  auto take = [&](int j) {
    done[j] = 1;
    CellTable::Cell* c = home[j];
    const uint32_t k = where[j], front = c->undone++;
    std::swap(order[k], order[front]);
    where[order[k].second] = k;
    where[order[front].second] = front;
    queue.push_back(j);
  };
  for (int seed = 0; seed < n; ++seed) {
    if (done[seed]) continue;
    queue.clear();
    take(seed);
    for (size_t q = 0; q < queue.size(); ++q) {
      const int a = queue[q];
      const Eigen::Vector3f p = pts[a];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            CellTable::Cell* r =
                table.Find(PackCell(cell[a][0] + dx, cell[a][1] + dy, cell[a][2] + dz));
            if (r == nullptr) continue;
            // take() moves the taken point to the front, behind `undone`: what is at k afterwards
            // was already looked at, so k simply goes on.
            for (uint32_t k = r->undone; k < r->end; ++k) {
              const int j = order[k].second;
              if ((pts[j] - p).squaredNorm() <= tol2) take(j);
            }
          }
    }
    if (static_cast<int>(queue.size()) >= min_size && static_cast<int>(queue.size()) <= max_size) {
      std::sort(queue.begin(), queue.end());
      out.push_back(queue);
    }
  }
  // Largest first, then by first index: a fixed order.
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return out;
}

float ConvexHullArea(std::vector<Eigen::Vector2f> p, std::vector<Eigen::Vector2f>* hull) {
  hull->clear();
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) {
    *hull = p;
    return 0.0f;
  }
  auto cross = [](const Eigen::Vector2f& o, const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2f> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  double area = 0;
  for (size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += static_cast<double>(a.x()) * b.y() - static_cast<double>(b.x()) * a.y();
  }
  *hull = std::move(h);
  return static_cast<float>(std::fabs(area) / 2.0);
}

ClusterStats Describe(const Points& pts, const std::vector<int>& idx, const Plane& floor) {
  ClusterStats s;
  s.points = static_cast<int>(idx.size());
  if (idx.empty()) return s;
  // An orthonormal basis (e1, e2) of the floor plane.
  const Eigen::Vector3f n = floor.n;
  const Eigen::Vector3f e1 =
      (std::fabs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ())
          .cross(n)
          .normalized();
  const Eigen::Vector3f e2 = n.cross(e1);
  s.bbox_min = s.bbox_max = pts[idx[0]];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2f> flat;
  flat.reserve(idx.size());
  for (int i : idx) {
    const Eigen::Vector3f& p = pts[i];
    sum += p.cast<double>();
    s.bbox_min = s.bbox_min.cwiseMin(p);
    s.bbox_max = s.bbox_max.cwiseMax(p);
    flat.emplace_back(p.dot(e1), p.dot(e2));
  }
  s.centroid = (sum / static_cast<double>(idx.size())).cast<float>();
  std::vector<Eigen::Vector2f> hull;
  s.hull_area = ConvexHullArea(std::move(flat), &hull);
  // The silhouette: across the line of sight (horizontal, at right angles to the sensor's ray to
  // the centroid) and up the floor's normal. A centroid straight below the sensor has no such
  // line: its footprint stands in.
  const Eigen::Vector3f ray = s.centroid - n * n.dot(s.centroid);
  if (ray.norm() > 1e-3f) {
    const Eigen::Vector3f across = n.cross(ray.normalized());
    std::vector<Eigen::Vector2f> front, unused;
    front.reserve(idx.size());
    for (int i : idx) front.emplace_back(pts[i].dot(across), pts[i].dot(n));
    s.view_area = ConvexHullArea(std::move(front), &unused);
  } else {
    s.view_area = s.hull_area;
  }
  // Back on the plane: a·e1 + b·e2 is orthogonal to n, so −d·n puts it on n·p + d = 0.
  for (const auto& h : hull) s.hull.push_back(h.x() * e1 + h.y() * e2 - floor.d * n);
  return s;
}

}  // namespace deixis::seg
