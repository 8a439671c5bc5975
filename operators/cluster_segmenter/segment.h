// One segmentation pass, shared by cluster_segmenter-style callers and `deixis segment`: the plane,
// then (optionally only within `radius` of a target) Euclidean clusters of what lies above it.
#pragma once

#include <optional>
#include <random>
#include <vector>

#include "graph/status.h"
#include "operators/cluster_segmenter/geometry.h"

namespace deixis::seg {

struct SegmentOptions {
  RansacOptions ransac;
  int plane_stride = 1;            // fit the plane on every n-th point
  float min_height_m = 0.015f;     // closer to the plane than this: plane
  float tolerance_m = 0.03f;       // d_th
  int min_points = 30, max_points = 10'000'000;
  std::optional<Eigen::Vector3f> target;  // crop to `radius_m` around it before clustering
  float radius_m = 0.55f;
};

struct SegmentResult {
  Plane plane;
  int plane_inliers = 0;
  std::vector<std::vector<int>> clusters;  // indices into the input points
  std::vector<ClusterStats> stats;
  double plane_ms = 0, cluster_ms = 0;
};

// `pts` must be finite. Fails when no plane is found.
Status Segment(const Points& pts, const SegmentOptions& opt, std::mt19937& rng, SegmentResult* out);

}  // namespace deixis::seg
