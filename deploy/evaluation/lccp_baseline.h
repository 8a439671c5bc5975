// PCL's own answer to touching objects, scored beside deixis's on the same labelled scenes: the
// points above the plane through supervoxels (Papon et al., CVPR 2013) merged by local convexity
// (LCCP, Stein et al., CVPR 2014). A baseline for `deixis segment-score --method lccp`, not a
// method of the cluster_segmenter (results.md says why the operator does not use it).
// The parameters are those of PCL's LCCP example (supervoxels of 7.5 mm voxels and 3 cm seeds,
// no colour, normals weighted 4; a 10 degree concavity tolerance, the smoothness check) but two,
// chosen on mOSD's 15 development scenes among 17 variants (voxel and seed sizes, concavity,
// extended convexity, sanity criterion, smallest segment): the sanity criterion on and segments
// of fewer than 3 supervoxels merged into a neighbour. With the example's own values it finds 36
// of the 51 parts with 3.6 extra clusters a scene; with these, 44 with 0.6. Chosen on the scenes
// it is scored on, which favours the baseline.
#pragma once

#include <random>
#include <vector>

#include "graph/status.h"
#include "operators/cluster_segmenter/segment.h"

namespace deixis::eval {

struct LccpOptions {
  // Supervoxels.
  float voxel_m = 0.0075f, seed_m = 0.03f;
  float color_importance = 0, spatial_importance = 1, normal_importance = 4;
  // LCCP.
  float concavity_deg = 10, smoothness = 0.1f;
  bool smoothness_check = true, sanity_check = true;  // the example: sanity off
  unsigned k_factor = 0;                              // 1: the extended convexity criterion
  unsigned min_segment_supervoxels = 3;               // the example: 0
};

// The plane as deixis finds it (`plane_opt`: RANSAC, min_height_m, min_points), then LCCP on the
// points above it, kept in the grid's organized layout (the others NaN) as a PCL user would pass
// a Kinect cloud. Clusters of fewer than `plane_opt.min_points` points are dropped; the rest are
// indices into the grid, in `out->clusters`; `out->cluster_ms` times the supervoxels and LCCP.
Status LccpGrid(const seg::Points& grid, int width, int height,
                const seg::SegmentOptions& plane_opt, const LccpOptions& opt, std::mt19937& rng,
                seg::SegmentResult* out);

}  // namespace deixis::eval
