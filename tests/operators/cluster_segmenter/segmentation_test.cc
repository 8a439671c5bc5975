// Floor, pointing and objects (paper 2.1.4-2.1.5) on synthetic Kinect v2 frames with known
// geometry: a floor 0.7 m under the sensor, the paper's two milk bottles and a cookie box ~3 m
// away.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "operators/geometry/geometry.h"
#include "operators/pointing_estimator/pointing.h"
#include "operators/simulator/synthetic_scene.h"

namespace deixis {
namespace {

constexpr int kW = 512, kH = 424;
const seg::Intrinsics kK{365.0f, 365.0f, 256.0f, 212.0f};

using seg::Box;

std::vector<uint16_t> Render(float height, const std::vector<Box>& boxes, float tilt_deg = 0) {
  return seg::RenderBoxes(kW, kH, kK, height, boxes, tilt_deg);
}

Box OnFloor(float x, float z, float sx, float sz, float height, float floor_h) {
  return seg::BoxOnFloor(x, z, sx, sz, height, floor_h);
}

// The paper's set-up: two milk bottles and a cookie box about 3 m away, sensor 0.7 m up.
std::vector<Box> PaperScene(float floor_h) {
  return {OnFloor(-0.25f, 2.9f, 0.08f, 0.08f, 0.25f, floor_h),
          OnFloor(0.0f, 3.0f, 0.08f, 0.08f, 0.25f, floor_h),
          OnFloor(0.28f, 2.95f, 0.20f, 0.06f, 0.30f, floor_h)};
}

// Back-projection of a pixel with known depth lands where the camera model says.
TEST(DepthToPoints, BackProjectsKnownPixels) {
  std::vector<uint16_t> depth(kW * kH, 0);
  depth[212 * kW + 256] = 2000;  // the principal point, 2 m
  depth[0 * kW + 0] = 1000;      // top-left corner, 1 m
  seg::Points pts;
  seg::DepthToPoints(depth.data(), kW, kH, kK, 1, 8000, &pts);
  ASSERT_EQ(pts.size(), 2u);  // invalid (zero) pixels skipped
  EXPECT_NEAR(pts[0].x(), -256.0f / 365.0f, 1e-6);
  EXPECT_NEAR(pts[0].y(), 212.0f / 365.0f, 1e-6);  // image row 0 is up: positive y
  EXPECT_NEAR(pts[0].z(), 1.0f, 1e-6);
  EXPECT_NEAR(pts[1].x(), 0.0f, 1e-6);
  EXPECT_NEAR(pts[1].z(), 2.0f, 1e-6);
}

TEST(Floor, RansacFindsTheFloorUnderTheSensor) {
  auto depth = Render(0.7f, PaperScene(0.7f));
  seg::Points pts;
  seg::DepthToPoints(depth.data(), kW, kH, kK, 4, 8000, &pts);
  std::mt19937 rng(1);
  auto fit = seg::FitPlane(pts, {}, rng);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->plane.n.y(), 1.0f, 1e-3);
  EXPECT_NEAR(fit->plane.d, 0.7f, 0.005);  // y + 0.7 = 0
  EXPECT_LT(fit->iterations, 100);         // adaptive stopping: the floor is most of the image
}

// A regular cloud whose every 10th point lies on a table top 0.4 m above the floor (10% of the
// points; the rest is the floor): the floor is the plane. Scored on every (n / 20000)-th point, as
// before, the scoring saw only the table and returned it.
TEST(Floor, ARegularCloudDoesNotAliasTheScoring) {
  seg::Points pts;
  for (int i = 0; i < 200000; ++i) {
    const float x = -2.0f + 4.0f * static_cast<float>(i % 500) / 500,
                z = 1.0f + 3.0f * static_cast<float>(i / 500) / 400;
    pts.push_back({x, i % 10 == 0 ? -0.3f : -0.7f, z});
  }
  std::mt19937 rng(1);
  auto fit = seg::FitPlane(pts, {}, rng);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->plane.d, 0.7f, 0.01) << "the floor (y = -0.7), not the table (y = -0.3)";
  EXPECT_EQ(fit->inliers, 180000);
}

// A sensor tilted by 30° sees no floor within 15° of its y axis: no plane, so the caller falls
// back to the three floor points.
TEST(Floor, ATiltedSensorFindsNoFloorAndThreePointsGiveIt) {
  auto depth = Render(0.7f, {}, -30.0f);
  seg::Points pts;
  seg::DepthToPoints(depth.data(), kW, kH, kK, 4, 8000, &pts);
  std::mt19937 rng(1);
  seg::RansacOptions opt;
  opt.max_tilt_deg = 15;
  EXPECT_FALSE(seg::FitPlane(pts, opt, rng));
  auto three = seg::PlaneFromPoints({0, -0.7f, 2}, {1, -0.7f, 3}, {-1, -0.7f, 4});
  ASSERT_TRUE(three);
  EXPECT_NEAR(three->n.y(), 1.0f, 1e-6);
  EXPECT_NEAR(three->d, 0.7f, 1e-6);
  EXPECT_FALSE(seg::PlaneFromPoints({0, 0, 0}, {1, 1, 1}, {2, 2, 2}));  // collinear
}

const seg::Plane kFloor{{0, 1, 0}, 0.7f};

// Eq. 9 by hand: from a hand at (0.3, 0.2, 2) along (0, −1, 1)/√2 the floor y = −0.7 is reached
// 0.9 m further in z.
TEST(Pointing, IntersectsTheRayWithTheFloor) {
  auto t = pointing::Intersect({0.3f, 0.3f, 1.9f}, {0.3f, 0.2f, 2.0f}, kFloor, 0.0f);
  ASSERT_EQ(t.status, pointing::Status::kOk);
  EXPECT_NEAR(t.point.x(), 0.3f, 1e-5);
  EXPECT_NEAR(t.point.y(), -0.7f, 1e-5);
  EXPECT_NEAR(t.point.z(), 2.9f, 1e-5);
  // The backward correction moves it back towards the user along the floor.
  auto back = pointing::Intersect({0.3f, 0.3f, 1.9f}, {0.3f, 0.2f, 2.0f}, kFloor, 0.2f);
  EXPECT_NEAR(back.point.z(), 2.7f, 1e-5);
  EXPECT_NEAR(back.point.y(), -0.7f, 1e-5);
}

TEST(Pointing, AParallelOrUpwardRayHasNoTarget) {
  EXPECT_EQ(pointing::Intersect({0, 0, 2}, {0, 0, 2.5f}, kFloor, 0).status,
            pointing::Status::kParallelToFloor);
  EXPECT_EQ(pointing::Intersect({0, 0, 2}, {0, 0.3f, 2.3f}, kFloor, 0).status,
            pointing::Status::kPointsUpward);
  EXPECT_EQ(pointing::Intersect({0, 0, 2}, {0, 0, 2}, kFloor, 0).status,
            pointing::Status::kParallelToFloor);
}

TEST(Pointing, AveragesTheLastFramesOfTheArm) {
  pointing::ArmAverager a(3);
  for (int i = 0; i < 5; ++i) a.Push({0, 0, float(i)}, {0, 1, float(i)});
  EXPECT_FLOAT_EQ(a.elbow().z(), 3.0f);  // frames 2, 3, 4
  EXPECT_EQ(a.size(), 3u);
}

// The objects of a rendered scene within 0.55 m of `near` (the paper's crop), by Euclidean
// clustering at `tolerance`, described and sorted left to right.
std::vector<seg::ClusterStats> ObjectsLeftToRight(const std::vector<Box>& scene,
                                                  const Eigen::Vector3f& near, float tolerance) {
  auto depth = Render(0.7f, scene);
  seg::Points all, crop;
  seg::DepthToPoints(depth.data(), kW, kH, kK, 1, 8000, &all);
  seg::CropAboveFloor(all, near, 0.55f, kFloor, 0.015f, &crop);
  std::vector<seg::ClusterStats> stats;
  for (const auto& c : seg::EuclideanClusters(crop, tolerance, 30, 1000000))
    stats.push_back(seg::Describe(crop, c, kFloor));
  std::sort(stats.begin(), stats.end(),
            [](const auto& a, const auto& b) { return a.centroid.x() < b.centroid.x(); });
  return stats;
}

// The paper's scene: around the middle bottle, within 0.55 m, three objects of the right size.
TEST(Objects, FindsTheTwoBottlesAndTheBoxOfThePapersScene) {
  const auto stats = ObjectsLeftToRight(PaperScene(0.7f), {0.0f, -0.7f, 3.0f}, 0.03f);
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_NEAR(stats[0].centroid.x(), -0.25f, 0.03);
  EXPECT_NEAR(stats[1].centroid.x(), 0.0f, 0.03);
  EXPECT_NEAR(stats[2].centroid.x(), 0.28f, 0.03);
  // Bounding boxes: the bottles are 25 cm tall from the floor (what the sensor sees of them).
  EXPECT_NEAR(stats[0].bbox_max.y(), -0.7f + 0.25f, 0.02);
  for (const auto& s : stats)
    for (const auto& h : s.hull) EXPECT_NEAR(kFloor.Distance(h), 0.0f, 1e-4);  // hull on the floor
}

// Seen from 3 m at 0.7 m height the floor hulls are slivers, but the silhouettes are the faces the
// sensor sees: the box (20 cm wide, 30 cm tall) is clearly the biggest, as the user sees it.
TEST(Objects, TheBoxHasTheBiggestSilhouetteSeenFromAfar) {
  const auto stats = ObjectsLeftToRight(PaperScene(0.7f), {0.0f, -0.7f, 3.0f}, 0.03f);
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_GT(stats[2].view_area, 2.0f * stats[0].view_area);
  EXPECT_GT(stats[2].view_area, 2.0f * stats[1].view_area);
  // What the sensor sees of the box's face: 20 cm wide, up from the crop's 1.5 cm above the floor
  // to its 30 cm top.
  EXPECT_NEAR(stats[2].view_area, 0.20f * 0.285f, 0.008f);
  // A sliver on the floor, by contrast.
  EXPECT_LT(stats[2].hull_area, 0.5f * stats[2].view_area);
}

// Seen from 3 m at 0.7 m height the tops are one pixel row: the floor-projected hulls are slivers.
// After the robot has driven up (1.2 m away) the tops show, and the box is clearly the biggest.
TEST(Objects, TheBoxIsTheBiggestSeenFromNearby) {
  std::vector<Box> scene = {OnFloor(-0.2f, 1.2f, 0.08f, 0.08f, 0.25f, 0.7f),
                            OnFloor(0.0f, 1.25f, 0.08f, 0.08f, 0.25f, 0.7f),
                            OnFloor(0.22f, 1.2f, 0.20f, 0.06f, 0.30f, 0.7f)};
  const auto stats = ObjectsLeftToRight(scene, {0.0f, -0.7f, 1.25f}, 0.02f);
  ASSERT_EQ(stats.size(), 3u);
  EXPECT_GT(stats[2].hull_area, 1.5f * stats[0].hull_area);
  EXPECT_GT(stats[2].hull_area, 1.5f * stats[1].hull_area);
  EXPECT_NEAR(stats[2].hull_area, 0.20f * 0.06f, 0.004);  // the box's top, 20 x 6 cm
}

TEST(Objects, NothingNearAnEmptySpotOfFloor) {
  auto depth = Render(0.7f, PaperScene(0.7f));
  seg::Points all, crop;
  seg::DepthToPoints(depth.data(), kW, kH, kK, 1, 8000, &all);
  seg::CropAboveFloor(all, {-1.5f, -0.7f, 2.5f}, 0.55f, kFloor, 0.015f, &crop);
  EXPECT_TRUE(seg::EuclideanClusters(crop, 0.03f, 30, 100000).empty());
}

TEST(Hull, AreaOfAUnitSquareWithInteriorPoints) {
  std::vector<Eigen::Vector2f> pts = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5f, 0.5f}, {0.2f, 0.7f}};
  std::vector<Eigen::Vector2f> hull;
  EXPECT_FLOAT_EQ(seg::ConvexHullArea(pts, &hull), 1.0f);
  EXPECT_EQ(hull.size(), 4u);
}

}  // namespace
}  // namespace deixis

namespace deixis {
namespace {

TEST(Voxels, OnePointPerOccupiedVoxelAtItsMean) {
  seg::Points pts = {{0.001f, 0.001f, 0.001f}, {0.003f, 0.003f, 0.003f}, {0.012f, 0, 0}};
  seg::Points out;
  seg::VoxelDownsample(pts, 0.01f, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].x(), 0.002f, 1e-6);
  EXPECT_NEAR(out[1].x(), 0.012f, 1e-6);
}

}  // namespace
}  // namespace deixis
