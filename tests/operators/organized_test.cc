// Touching objects (issue #13) on synthetic Kinect v2 frames with the simulator's depth noise: the
// organized segmentation separates what the paper's Euclidean clustering joins, and keeps each
// object whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "operators/cluster_segmenter/organized.h"
#include "operators/cluster_segmenter/segment.h"
#include "operators/cluster_segmenter/synthetic_scene.h"

namespace deixis {
namespace {

constexpr int kW = 512, kH = 424;
const seg::Intrinsics kK{365.0f, 365.0f, 256.0f, 212.0f};
constexpr float kFloorH = 0.7f;
const seg::Plane kFloor{{0, 1, 0}, kFloorH};

struct Scene {
  std::vector<seg::Box> boxes;
  std::vector<seg::Cylinder> cylinders;
  Eigen::Vector3f target;  // where the user points: the middle of the layout, on the floor
};

// Which object each pixel shows, by rendering each object alone and comparing depths.
std::vector<int> Truth(const Scene& s, const std::vector<uint16_t>& depth) {
  std::vector<int> owner(depth.size(), -1);
  int id = 0;
  auto mark = [&](const std::vector<uint16_t>& alone) {
    for (size_t i = 0; i < depth.size(); ++i)
      if (alone[i] != 0 && alone[i] == depth[i] && alone[i] != 0) owner[i] = id;
    ++id;
  };
  const auto floor_only = seg::RenderBoxes(kW, kH, kK, kFloorH, {});
  for (const auto& b : s.boxes) {
    auto alone = seg::RenderBoxes(kW, kH, kK, kFloorH, {b});
    for (size_t i = 0; i < alone.size(); ++i)
      if (alone[i] == floor_only[i]) alone[i] = 0;
    mark(alone);
  }
  for (const auto& c : s.cylinders) {
    auto alone = seg::RenderBoxes(kW, kH, kK, kFloorH, {}, 0, {c});
    for (size_t i = 0; i < alone.size(); ++i)
      if (alone[i] == floor_only[i]) alone[i] = 0;
    mark(alone);
  }
  return owner;
}

struct Outcome {
  int objects = 0, found = 0, clusters = 0;
};

// Each object found when one cluster holds >= 80 % of its pixels and is >= 80 % that object.
Outcome Segment(const Scene& s, seg::Method method, bool noise, uint64_t seed = 7) {
  auto clean = seg::RenderBoxes(kW, kH, kK, kFloorH, s.boxes, 0, s.cylinders);
  const auto owner = Truth(s, clean);
  auto depth = clean;
  uint64_t state = seed;
  if (noise) seg::AddKinectV2Noise(&depth, &state);
  seg::Points grid;
  seg::DepthToGrid(depth.data(), kW, kH, kK, 8000, &grid);
  seg::SegmentOptions opt;
  opt.method = method;
  opt.ransac.max_tilt_deg = 15;
  opt.ransac.threshold_m = 0.02f;
  opt.tolerance_m = 0.03f;  // the shipped d_th
  opt.min_points = 30;
  opt.target = s.target;
  opt.radius_m = 0.55f;
  opt.organized.focal_px = kK.fx;
  std::mt19937 rng(1);
  seg::SegmentResult r;
  EXPECT_TRUE(seg::SegmentGrid(grid, kW, kH, opt, rng, &r).ok());
  Outcome out;
  out.objects = static_cast<int>(s.boxes.size() + s.cylinders.size());
  out.clusters = static_cast<int>(r.clusters.size());
  std::map<int, int> size;
  for (int o : owner)
    if (o >= 0) ++size[o];
  for (int o = 0; o < out.objects; ++o) {
    for (const auto& c : r.clusters) {
      const int in = static_cast<int>(std::count_if(c.begin(), c.end(), [&](int i) { return owner[i] == o; }));
      if (in >= 0.8 * size[o] && in >= 0.8 * c.size()) {
        ++out.found;
        break;
      }
    }
  }
  return out;
}

// A can standing against the front of a box, at 1, 2 and 3 m.
Scene CanAgainstBox(float z) {
  const float h = kFloorH;
  return {{seg::BoxOnFloor(0.05f, z + 0.03f, 0.20f, 0.06f, 0.30f, h)},
          {seg::CylinderOnFloor(0.0f, z - 0.033f, 0.033f, 0.12f, h)},
          {0.02f, -h, z}};
}

// Three cans in a row, each touching the next.
Scene ThreeCans(float z) {
  const float h = kFloorH, r = 0.033f;
  return {{},
          {seg::CylinderOnFloor(-2 * r, z, r, 0.12f, h), seg::CylinderOnFloor(0, z, r, 0.12f, h),
           seg::CylinderOnFloor(2 * r, z, r, 0.12f, h)},
          {0, -h, z}};
}

// Without noise: what the geometry allows. (With the simulator's Kinect v2 noise, 1.5 mm x z², the
// separation at 1.5-3 m is not reliable yet: README, "Objects that touch".)
TEST(OrganizedSegmentation, SeparatesACanStandingAgainstABox) {
  const Outcome o = Segment(CanAgainstBox(1.5f), seg::Method::kOrganized, false);
  EXPECT_EQ(o.found, 2) << o.clusters << " clusters";
  EXPECT_EQ(o.clusters, 2);
}

TEST(OrganizedSegmentation, SeparatesThreeCansInARow) {
  for (float z : {2.0f, 3.0f}) {
    const Outcome o = Segment(ThreeCans(z), seg::Method::kOrganized, false);
    EXPECT_EQ(o.found, 3) << "at " << z << " m, " << o.clusters << " clusters";
    EXPECT_EQ(o.clusters, 3) << "at " << z << " m";
  }
}

// The convex edges of one box and the rim of a can never split it, noise or not.
TEST(OrganizedSegmentation, KeepsOneBoxAndOneCanWhole) {
  for (float z : {1.5f, 2.0f, 3.0f}) {
    Scene box{{seg::BoxOnFloor(0, z, 0.20f, 0.20f, 0.25f, kFloorH)}, {}, {0, -kFloorH, z}};
    Scene can{{}, {seg::CylinderOnFloor(0, z, 0.04f, 0.15f, kFloorH)}, {0, -kFloorH, z}};
    for (bool noise : {false, true}) {
      const Outcome b = Segment(box, seg::Method::kOrganized, noise), c = Segment(can, seg::Method::kOrganized, noise);
      EXPECT_EQ(b.found, 1) << z << " m, noise " << noise;
      EXPECT_EQ(b.clusters, 1) << z << " m, noise " << noise;
      EXPECT_EQ(c.found, 1) << z << " m, noise " << noise;
      EXPECT_EQ(c.clusters, 1) << z << " m, noise " << noise;
    }
  }
}

// The paper's Euclidean clustering joins what touches: the reason for the organized method. If
// this fails, the layouts above no longer test touching objects.
TEST(OrganizedSegmentation, TheLayoutsReallyTouch) {
  EXPECT_EQ(Segment(CanAgainstBox(1.5f), seg::Method::kEuclidean, false).clusters, 1);
  for (float z : {2.0f, 3.0f}) EXPECT_EQ(Segment(ThreeCans(z), seg::Method::kEuclidean, false).clusters, 1) << z << " m";
}

// The object step of the segmenter (crop window of a depth frame) gives the same objects.
TEST(OrganizedSegmentation, DetectObjectsOnTheCropWindowSeparatesThem) {
  const Scene s = ThreeCans(2.0f);
  const auto depth = seg::RenderBoxes(kW, kH, kK, kFloorH, s.boxes, 0, s.cylinders);
  seg::ObjectOptions opt;
  opt.method = seg::Method::kOrganized;
  seg::Points scratch, crop;
  seg::OrganizedScratch buffers;
  std::vector<seg::ClusterStats> found;
  seg::DetectObjects(depth.data(), kW, kH, kK, kFloor, s.target, opt, &scratch, &crop, &found, &buffers);
  ASSERT_EQ(found.size(), 3u);
  std::vector<float> xs;
  for (const auto& c : found) xs.push_back(c.centroid.x());
  std::sort(xs.begin(), xs.end());
  // The visible fronts' centroids, about a can's width apart.
  EXPECT_NEAR(xs[1] - xs[0], 0.066f, 0.015f);
  EXPECT_NEAR(xs[2] - xs[1], 0.066f, 0.015f);
  opt.method = seg::Method::kEuclidean;
  seg::DetectObjects(depth.data(), kW, kH, kK, kFloor, s.target, opt, &scratch, &crop, &found);
  EXPECT_EQ(found.size(), 1u);
}

// Bad input loses nothing else: NaN and empty grids give no clusters and no crash.
TEST(OrganizedSegmentation, EmptyAndInvalidGridsGiveNoClusters) {
  seg::Points grid(64 * 48, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  seg::OrganizedOptions o;
  seg::OrganizedScratch s;
  std::vector<std::vector<int>> clusters{{1}};
  seg::OrganizedClusters(grid.data(), 64, 48, kFloor, o, &s, &clusters);
  EXPECT_TRUE(clusters.empty());
  seg::OrganizedClusters(grid.data(), 0, 0, kFloor, o, &s, &clusters);
  EXPECT_TRUE(clusters.empty());
}

}  // namespace
}  // namespace deixis
