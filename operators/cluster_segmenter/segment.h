// One segmentation pass, shared by cluster_segmenter-style callers and `deixis segment`: the plane,
// then (optionally only within `radius` of a target) Euclidean clusters of what lies above it.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/cluster_segmenter/organized.h"
#include "operators/geometry/geometry.h"

namespace deixis::seg {

// How the objects above the plane are separated.
//   kEuclidean  the paper's Euclidean cluster extraction (2.1.5): touching objects come out as one
//   kOrganized  boundaries on the depth grid (depth jumps, concave creases), organized.h
enum class Method { kEuclidean, kOrganized };
const char* MethodName(Method m);
// "euclidean" or "organized"; false otherwise.
bool ParseMethod(const std::string& s, Method* m);

struct SegmentOptions {
  Method method = Method::kEuclidean;
  OrganizedOptions
      organized;  // kOrganized: its radius, target and min_height are taken from here below
  RansacOptions ransac;
  int plane_stride = 1;         // fit the plane on every n-th point
  float min_height_m = 0.015f;  // closer to the plane than this: plane
  float tolerance_m = 0.03f;    // d_th
  int min_points = 30, max_points = 10'000'000;
  std::optional<Eigen::Vector3f> target;  // crop to `radius_m` around it before clustering
  float radius_m = 0.55f;
  // The wall clock for plane_ms and cluster_ms (the command line's and the evaluation's steady
  // clock, in ns); null, as in the graph, leaves them 0: the operator reads no clock of its own.
  int64_t (*clock_ns)() = nullptr;
};

struct SegmentResult {
  Plane plane;
  int plane_inliers = 0;
  std::vector<std::vector<int>> clusters;  // indices into the input points
  std::vector<ClusterStats> stats;
  double plane_ms = 0, cluster_ms = 0;  // with SegmentOptions::clock_ns only
};

// `pts` must be finite. Fails when no plane is found. Euclidean clustering only (the points have no
// grid).
Status Segment(const Points& pts, const SegmentOptions& opt, std::mt19937& rng, SegmentResult* out);

// The same on an organized grid (row major, width x height, NaN where there is no measurement), by
// either method; clusters are indices into the grid (for a PCD file: its point order).
Status SegmentGrid(const Points& grid, int width, int height, const SegmentOptions& opt,
                   std::mt19937& rng, SegmentResult* out);

// A depth image as an organized grid: NaN where the depth is 0 or >= max_mm.
void DepthToGrid(const uint16_t* depth_mm, int width, int height, const Intrinsics& k,
                 uint16_t max_mm, Points* grid);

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
  Method method = Method::kEuclidean;
  OrganizedOptions
      organized;  // kOrganized (focal length, creases, jumps); radius, heights, sizes from above
};
// With kOrganized the window is kept as a grid (`scratch`, NaN where empty) and `organized` holds
// the segmenter's buffers; `frames` (width x height, or null) says per pixel how many frames
// depth_mm averages (DepthAverage), so that the organized method expects less noise there.
void DetectObjects(const uint16_t* depth_mm, int width, int height, const Intrinsics& k,
                   const Plane& floor, const Eigen::Vector3f& target, const ObjectOptions& opt,
                   Points* scratch, Points* crop, std::vector<ClusterStats>* out,
                   OrganizedScratch* organized = nullptr, const uint8_t* frames = nullptr);

}  // namespace deixis::seg
