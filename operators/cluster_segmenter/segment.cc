#include "operators/cluster_segmenter/segment.h"

#include <fmt/format.h>

#include <chrono>

namespace deixis::seg {

Status Segment(const Points& pts, const SegmentOptions& opt, std::mt19937& rng, SegmentResult* out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  Points sample;
  const Points* fit_on = &pts;
  if (opt.plane_stride > 1) {
    for (size_t i = 0; i < pts.size(); i += static_cast<size_t>(opt.plane_stride)) sample.push_back(pts[i]);
    fit_on = &sample;
  }
  auto fit = FitPlane(*fit_on, opt.ransac, rng);
  if (!fit) return NotFound(fmt::format("no plane within {}° of the axis among {} points", opt.ransac.max_tilt_deg, pts.size()));
  *out = SegmentResult{};
  out->plane = fit->plane;
  for (const auto& p : pts) out->plane_inliers += std::fabs(fit->plane.Distance(p)) <= opt.ransac.threshold_m;
  const auto t1 = Clock::now();
  // Above the plane (and near the target), in the input's indices.
  Points above;
  std::vector<int> index;
  const float r2 = opt.radius_m * opt.radius_m;
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
    if (opt.target && (pts[i] - *opt.target).squaredNorm() > r2) continue;
    if (fit->plane.Distance(pts[i]) <= opt.min_height_m) continue;
    above.push_back(pts[i]);
    index.push_back(i);
  }
  for (auto& c : EuclideanClusters(above, opt.tolerance_m, opt.min_points, opt.max_points)) {
    out->stats.push_back(Describe(above, c, fit->plane));
    for (int& i : c) i = index[i];
    out->clusters.push_back(std::move(c));
  }
  const auto t2 = Clock::now();
  out->plane_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out->cluster_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return OkStatus();
}

}  // namespace deixis::seg
