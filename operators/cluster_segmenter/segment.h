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

// The objects near a pointed location once the floor is known (paper 2.1.5), doing only the work
// the answer needs: back-project just the pixels whose rays can reach the sphere of `radius`
// around `target` (its bounding box projected into the image), at full resolution; keep the points
// in the sphere and above the floor; cluster them. `scratch` and `crop` are reused buffers.
struct ObjectOptions {
  float radius_m = 0.55f, min_height_m = 0.015f, tolerance_m = 0.03f;
  int min_points = 30, max_points = 200000;
  // > 0: cluster the cropped points on a voxel grid of this edge (point counts are then voxels).
  // For close, dense views; at the paper's 3 m a Kinect v2 gives a point every ~8 mm anyway.
  float voxel_m = 0;
};
void DetectObjects(const uint16_t* depth_mm, int width, int height, const Intrinsics& k, const Plane& floor,
                   const Eigen::Vector3f& target, const ObjectOptions& opt, Points* scratch, Points* crop,
                   std::vector<ClusterStats>* out);

}  // namespace deixis::seg
