#include "operators/cluster_segmenter/segment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::seg {

namespace {
// The stages' wall time, from the caller's clock (SegmentOptions::clock_ns), in ms.
double Tick(const SegmentOptions& o) { return o.clock_ns != nullptr ? o.clock_ns() / 1e6 : 0.0; }
}  // namespace

const char* MethodName(Method m) { return m == Method::kOrganized ? "organized" : "euclidean"; }

bool ParseMethod(const std::string& s, Method* m) {
  if (s == "euclidean")
    *m = Method::kEuclidean;
  else if (s == "organized")
    *m = Method::kOrganized;
  else
    return false;
  return true;
}

void DepthToGrid(const uint16_t* depth, int width, int height, const Intrinsics& k, uint16_t max_mm,
                 Points* grid) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  grid->assign(static_cast<size_t>(width) * height, Eigen::Vector3f::Constant(nan));
  const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const size_t i = static_cast<size_t>(v) * width + u;
      const uint16_t d = depth[i];
      if (d == 0 || d >= max_mm) continue;
      const float z = d * 0.001f;
      (*grid)[i] = {(static_cast<float>(u) - k.cx) * ifx * z,
                    (k.cy - static_cast<float>(v)) * ify * z, z};
    }
}

namespace {
// The plane step both methods share: RANSAC on every plane_stride-th point; `out` reset to hold it.
Status FitPlaneOf(const Points& pts, const SegmentOptions& opt, std::mt19937& rng,
                  SegmentResult* out) {
  Points sample;
  const Points* fit_on = &pts;
  if (opt.plane_stride > 1) {
    for (size_t i = 0; i < pts.size(); i += static_cast<size_t>(opt.plane_stride))
      sample.push_back(pts[i]);
    fit_on = &sample;
  }
  auto fit = FitPlane(*fit_on, opt.ransac, rng);
  if (!fit)
    return NotFound(fmt::format("no plane within {}° of the axis among {} points",
                                opt.ransac.max_tilt_deg, pts.size()));
  *out = SegmentResult{};
  out->plane = fit->plane;
  for (const auto& p : pts)
    out->plane_inliers += std::fabs(fit->plane.Distance(p)) <= opt.ransac.threshold_m;
  return OkStatus();
}
}  // namespace

Status SegmentGrid(const Points& grid, int width, int height, const SegmentOptions& opt,
                   std::mt19937& rng, SegmentResult* out) {
  if (static_cast<size_t>(width) * height != grid.size())
    return InvalidArgument(fmt::format("a {}x{} grid needs {} points, not {}", width, height,
                                       static_cast<size_t>(width) * height, grid.size()));
  Points finite;
  std::vector<int> index;
  finite.reserve(grid.size());
  for (int i = 0; i < static_cast<int>(grid.size()); ++i)
    if (grid[i].allFinite()) {
      finite.push_back(grid[i]);
      index.push_back(i);
    }
  if (opt.method == Method::kEuclidean) {
    if (Status st = Segment(finite, opt, rng, out); !st.ok()) return st;
    for (auto& c : out->clusters)
      for (int& i : c) i = index[i];
    return OkStatus();
  }
  if (height < 2)
    return InvalidArgument("the organized method needs an organized cloud (this one has one row)");
  const auto t0 = Tick(opt);
  DEIXIS_RETURN_IF_ERROR(FitPlaneOf(finite, opt, rng, out));
  const auto t1 = Tick(opt);
  OrganizedOptions o = opt.organized;
  o.min_height_m = opt.min_height_m;
  o.min_points = opt.min_points;
  o.max_points = opt.max_points;
  o.target = opt.target;
  o.radius_m = opt.radius_m;
  OrganizedScratch scratch;
  OrganizedClusters(grid.data(), width, height, out->plane, o, &scratch, &out->clusters);
  for (const auto& c : out->clusters) out->stats.push_back(Describe(grid, c, out->plane));
  out->plane_ms = (t1 - t0);
  out->cluster_ms = Tick(opt) - t1;
  return OkStatus();
}

Status Segment(const Points& pts, const SegmentOptions& opt, std::mt19937& rng,
               SegmentResult* out) {
  const auto t0 = Tick(opt);
  DEIXIS_RETURN_IF_ERROR(FitPlaneOf(pts, opt, rng, out));
  const auto t1 = Tick(opt);
  // Above the plane (and near the target), in the input's indices.
  Points above;
  std::vector<int> index;
  const float r2 = opt.radius_m * opt.radius_m;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    if (opt.target && (pts[i] - *opt.target).squaredNorm() > r2) continue;
    if (out->plane.Distance(pts[i]) <= opt.min_height_m) continue;
    above.push_back(pts[i]);
    index.push_back(i);
  }
  for (auto& c : EuclideanClusters(above, opt.tolerance_m, opt.min_points, opt.max_points)) {
    out->stats.push_back(Describe(above, c, out->plane));
    for (int& i : c) i = index[i];
    out->clusters.push_back(std::move(c));
  }
  const auto t2 = Tick(opt);
  out->plane_ms = (t1 - t0);
  out->cluster_ms = (t2 - t1);
  return OkStatus();
}

void DetectObjects(const uint16_t* depth, int w, int h, const Intrinsics& k, const Plane& floor,
                   const Eigen::Vector3f& c, const ObjectOptions& opt, Points* scratch,
                   Points* crop, std::vector<ClusterStats>* out, OrganizedScratch* organized,
                   const uint8_t* frames) {
  out->clear();
  scratch->clear();
  const float r = opt.radius_m;
  if (opt.method == Method::kOrganized) {
    // The sphere's window of the image, kept as a grid (NaN where there is no depth).
    if (c.z() + r <= 0.1f) return;
    const float z = std::max(c.z() - r, 0.1f);
    const int u0 = std::max(0, static_cast<int>(std::floor(k.cx + k.fx * (c.x() - r) / z)));
    const int u1 = std::min(w - 1, static_cast<int>(std::ceil(k.cx + k.fx * (c.x() + r) / z)));
    const int v0 = std::max(0, static_cast<int>(std::floor(k.cy - k.fy * (c.y() + r) / z)));
    const int v1 = std::min(h - 1, static_cast<int>(std::ceil(k.cy - k.fy * (c.y() - r) / z)));
    if (u1 < u0 || v1 < v0) return;
    const int ww = u1 - u0 + 1, hh = v1 - v0 + 1;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    scratch->assign(static_cast<size_t>(ww) * hh, Eigen::Vector3f::Constant(nan));
    const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
    for (int vv = v0; vv <= v1; ++vv)
      for (int uu = u0; uu <= u1; ++uu) {
        const uint16_t d = depth[static_cast<size_t>(vv) * w + uu];
        if (d == 0) continue;
        const float zz = d * 0.001f;
        (*scratch)[static_cast<size_t>(vv - v0) * ww + (uu - u0)] = {(uu - k.cx) * ifx * zz,
                                                                     (k.cy - vv) * ify * zz, zz};
      }
    OrganizedOptions o = opt.organized;
    o.focal_px = k.fx;
    o.min_height_m = opt.min_height_m;
    o.min_points = opt.min_points;
    o.max_points = opt.max_points;
    o.target = c;
    o.radius_m = r;
    OrganizedScratch local;
    OrganizedScratch* buffers = organized ? organized : &local;
    if (frames) {
      buffers->frames.resize(static_cast<size_t>(ww) * hh);
      for (int vv = v0; vv <= v1; ++vv)
        std::copy_n(frames + static_cast<size_t>(vv) * w + u0, ww,
                    buffers->frames.begin() + static_cast<ptrdiff_t>(vv - v0) * ww);
      o.frames = buffers->frames.data();
    }
    std::vector<std::vector<int>> clusters;
    OrganizedClusters(scratch->data(), ww, hh, floor, o, buffers, &clusters);
    for (const auto& idx : clusters) out->push_back(Describe(*scratch, idx, floor));
    return;
  }
  if (c.z() + r > 0.1f) {
    // The sphere's bounding box seen from the sensor: at its nearest depth it is widest.
    const float z = std::max(c.z() - r, 0.1f);
    auto u = [&](float x) { return k.cx + k.fx * x / z; };
    auto v = [&](float y) { return k.cy - k.fy * y / z; };
    const int u0 = std::max(0, static_cast<int>(std::floor(u(c.x() - r))));
    const int u1 = std::min(w - 1, static_cast<int>(std::ceil(u(c.x() + r))));
    const int v0 = std::max(0, static_cast<int>(std::floor(v(c.y() + r))));
    const int v1 = std::min(h - 1, static_cast<int>(std::ceil(v(c.y() - r))));
    const float ifx = 1.0f / k.fx, ify = 1.0f / k.fy;
    for (int vv = v0; vv <= v1; ++vv)
      for (int uu = u0; uu <= u1; ++uu) {
        const uint16_t d = depth[static_cast<size_t>(vv) * w + uu];
        if (d == 0) continue;
        const float zz = d * 0.001f;
        scratch->emplace_back((uu - k.cx) * ifx * zz, (k.cy - vv) * ify * zz, zz);
      }
  }
  CropAboveFloor(*scratch, c, r, floor, opt.min_height_m, crop);
  if (opt.voxel_m > 0) {
    VoxelDownsample(*crop, opt.voxel_m, scratch);
    crop->swap(*scratch);
  }
  for (const auto& idx : EuclideanClusters(*crop, opt.tolerance_m, opt.min_points, opt.max_points))
    out->push_back(Describe(*crop, idx, floor));
}

}  // namespace deixis::seg
