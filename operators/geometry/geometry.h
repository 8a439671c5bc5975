// Geometry of paper 2.1.4-2.1.5 as plain Eigen logic: depth to points, the floor plane (RANSAC
// with adaptive stopping, or three given points), cropping, Euclidean clustering and hull areas.
//
// Coordinates: the sensor's camera space (metres, y up, z forward). A depth pixel (u, v) with depth
// z back-projects to x = (u − cx)·z/fx, y = (cy − v)·z/fy (image rows grow downwards).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace deixis::seg {

using Points = std::vector<Eigen::Vector3f>;

struct Intrinsics {
  float fx, fy, cx, cy;
};

// Every `stride`-th pixel in both directions with 0 < depth < max_mm; invalid pixels skipped.
void DepthToPoints(const uint16_t* depth_mm, int width, int height, const Intrinsics& k, int stride,
                   uint16_t max_mm, Points* out);

// n·p + d = 0 with |n| = 1.
struct Plane {
  Eigen::Vector3f n{0, 1, 0};
  float d = 0;
  float Distance(const Eigen::Vector3f& p) const { return n.dot(p) + d; }
};

// The plane through three points; nullopt when they are (nearly) collinear. The normal is turned
// to have a positive y (up).
std::optional<Plane> PlaneFromPoints(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                     const Eigen::Vector3f& c);

struct RansacOptions {
  float threshold_m = 0.02f;  // inlier distance
  float confidence = 0.99f;   // adaptive stopping: stop when this sure of the best model
  int max_iterations = 500;
  // Only planes whose normal is within this angle of `axis` are candidates (the floor).
  float max_tilt_deg = 15.0f;
  Eigen::Vector3f axis{0, 1, 0};
};

struct PlaneFit {
  Plane plane;
  int inliers = 0;
  int iterations = 0;
};

// RANSAC over `pts` among planes near `axis`, refined by least squares on the inliers; nullopt when
// none is found or the refined plane is tilted more than allowed.
// Hand-written (not PCL's SACSegmentation) because the constraint on the normal is applied inside
// the loop and the sample count adapts to the inlier ratio: see bench/segmentation_bench.
std::optional<PlaneFit> FitPlane(const Points& pts, const RansacOptions& opt, std::mt19937& rng);

// Least-squares plane of points (smallest eigenvector of their covariance), normal up.
std::optional<Plane> FitLeastSquares(const Points& pts);

// One point per occupied voxel of edge `voxel` (the mean of its points), in a fixed order; for the
// work that does not need full resolution. `voxel` <= 0 copies.
void VoxelDownsample(const Points& pts, float voxel, Points* out);

// Points within `radius` of `center`, keeping those more than `min_height` above `floor`.
void CropAboveFloor(const Points& pts, const Eigen::Vector3f& center, float radius,
                    const Plane& floor, float min_height, Points* out);

// Euclidean cluster extraction (paper 2.1.5): connected components of the graph joining points
// closer than `tolerance`, kept when their size is in [min_size, max_size]. Uses a hash grid of
// cell size `tolerance`, so it is linear in the number of points for a bounded density.
std::vector<std::vector<int>> EuclideanClusters(const Points& pts, float tolerance, int min_size,
                                                int max_size);

struct ClusterStats {
  Eigen::Vector3f centroid{0, 0, 0};
  Eigen::Vector3f bbox_min{0, 0, 0}, bbox_max{0, 0, 0};
  float hull_area = 0;                // m², of the points projected on the floor plane
  std::vector<Eigen::Vector3f> hull;  // hull vertices, on the floor plane
  // m², the convex hull of the points projected on the upright plane facing the sensor (through
  // the sensor's origin, the points' frame): the object's silhouette, its size as the sensor and a
  // person beside it see it. A Kinect sees only the front of an object, so that the floor hull of
  // a box seen face on from 3 m is a strip a few centimetres deep, hardly larger than a bottle's
  // (the paper computes "each cluster's convex hull ... its area" without saying on what).
  float view_area = 0;
  int points = 0;
};
ClusterStats Describe(const Points& pts, const std::vector<int>& idx, const Plane& floor);

// Area of the convex hull of 2-D points (Andrew's monotone chain); the hull into `hull`.
float ConvexHullArea(std::vector<Eigen::Vector2f> pts, std::vector<Eigen::Vector2f>* hull);

}  // namespace deixis::seg
