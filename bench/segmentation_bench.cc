// The object-detection step (paper 2.1.5: from a depth frame and a pointed location to the object
// candidates) and the floor calibration, deixis against the plain PCL pipeline, in one run.
//
//   deixis  DetectObjects: the floor is known from calibration; only the pixels that can reach the
//           sphere around the target are back-projected, then cropped, then clustered (hash grid).
//   deixis organized: the same step by the organized segmentation (organized.h) on the window.
//   PCL fair the same work as deixis's step with PCL's parts: floor known, crop to r first (the
//           paper's order, 2.1.5), EuclideanClusterExtraction (KdTree), ConvexHull per cluster.
//   PCL     the whole cloud at full resolution: SACSegmentation (plane) + ExtractIndices +
//           EuclideanClusterExtraction (KdTree) + ProjectInliers and ConvexHull per cluster; no
//           crop first (what a plain PCL pipeline does; not the paper's order).
// Calibration: deixis FitPlane (RANSAC, adaptive stopping, normal constrained inside the loop) on
// every 4th pixel, against PCL's SACSegmentation on the same points.
//
//   build/bench/segmentation_bench [--reps N] [--data DIR]
#include <fmt/format.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

#include "operators/cloud_io/cloud_io.h"
#include "operators/cluster_segmenter/depth_average.h"
#include "operators/cluster_segmenter/segment.h"
#include "operators/simulator/synthetic_scene.h"

namespace {

using namespace deixis;

struct Figures {
  double median, p99;
  size_t result;
};

Figures Time(int reps, const std::function<size_t()>& fn) {
  std::vector<double> ms;
  size_t result = 0;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    result = fn();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[std::min(ms.size() - 1, static_cast<size_t>(0.99 * ms.size()))],
          result};
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const seg::Points& pts) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr c(new pcl::PointCloud<pcl::PointXYZ>);
  c->reserve(pts.size());
  for (const auto& p : pts) c->push_back({p.x(), p.y(), p.z()});
  return c;
}

// The plain PCL pipeline on a whole cloud; returns the number of clusters.
size_t PclPipeline(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, float tolerance) {
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(0.015);
  sac.setMaxIterations(200);
  sac.setInputCloud(cloud);
  pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
  pcl::ModelCoefficients::Ptr coeff(new pcl::ModelCoefficients);
  sac.segment(*inliers, *coeff);
  pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::ExtractIndices<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setIndices(inliers);
  ex.setNegative(true);
  ex.filter(*rest);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(rest);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(30);
  ec.setMaxClusterSize(10000000);
  ec.setSearchMethod(tree);
  ec.setInputCloud(rest);
  ec.extract(clusters);
  double area = 0;
  for (const auto& c : clusters) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr part(new pcl::PointCloud<pcl::PointXYZ>),
        flat(new pcl::PointCloud<pcl::PointXYZ>), hull(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(*rest, c, *part);
    pcl::ProjectInliers<pcl::PointXYZ> proj;
    proj.setModelType(pcl::SACMODEL_PLANE);
    proj.setInputCloud(part);
    proj.setModelCoefficients(coeff);
    proj.filter(*flat);
    pcl::ConvexHull<pcl::PointXYZ> ch;
    ch.setInputCloud(flat);
    ch.setDimension(2);
    ch.reconstruct(*hull);
    area += static_cast<double>(hull->size());  // (its area is not needed for the timing)
  }
  return clusters.size() + (area < 0 ? 1 : 0);
}

// The fair baseline: the same work as deixis's step, in PCL: the floor known, the points within
// `radius` of the target and above the floor kept first (the paper's order, 2.1.5), then
// EuclideanClusterExtraction (KdTree) and a ConvexHull per cluster, the same thresholds.
size_t PclCropFirst(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const seg::Plane& floor,
                    const Eigen::Vector3f& at, float radius, float min_height, float tolerance) {
  pcl::PointIndices::Ptr keep(new pcl::PointIndices);
  const float r2 = radius * radius;
  for (int i = 0; i < static_cast<int>(cloud->size()); ++i) {
    const Eigen::Vector3f p = (*cloud)[i].getVector3fMap();
    if ((p - at).squaredNorm() <= r2 && floor.Distance(p) > min_height) keep->indices.push_back(i);
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr crop(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::ExtractIndices<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setIndices(keep);
  ex.filter(*crop);
  if (crop->empty()) return 0;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(crop);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(30);
  ec.setMaxClusterSize(10000000);
  ec.setSearchMethod(tree);
  ec.setInputCloud(crop);
  ec.extract(clusters);
  pcl::ModelCoefficients::Ptr coeff(new pcl::ModelCoefficients);
  coeff->values = {floor.n.x(), floor.n.y(), floor.n.z(), floor.d};
  size_t hull_points = 0;
  for (const auto& c : clusters) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr part(new pcl::PointCloud<pcl::PointXYZ>),
        flat(new pcl::PointCloud<pcl::PointXYZ>), hull(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::copyPointCloud(*crop, c, *part);
    pcl::ProjectInliers<pcl::PointXYZ> proj;
    proj.setModelType(pcl::SACMODEL_PLANE);
    proj.setInputCloud(part);
    proj.setModelCoefficients(coeff);
    proj.filter(*flat);
    pcl::ConvexHull<pcl::PointXYZ> ch;
    ch.setInputCloud(flat);
    ch.setDimension(2);
    ch.reconstruct(*hull);
    hull_points += hull->size();
  }
  return clusters.size() + (hull_points == 0 && !clusters.empty() ? 0 : 0);
}

size_t PclPlane(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud) {
  pcl::SACSegmentation<pcl::PointXYZ> sac;
  sac.setModelType(pcl::SACMODEL_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setDistanceThreshold(0.02);
  sac.setMaxIterations(500);
  sac.setInputCloud(cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeff;
  sac.segment(inliers, coeff);
  return inliers.indices.size();
}

void Row(const char* what, const Figures& f, const char* unit) {
  fmt::print("  {:<62} median {:8.2f} ms   p99 {:8.2f} ms   ({} {})\n", what, f.median, f.p99,
             f.result, unit);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 100;
  std::string data = "../shared/data";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--data") && i + 1 < argc)
      data = argv[++i];
  }
  // Synthetic Kinect v2 frame: the paper's scene, sensor 0.7 m above the floor, objects at 3 m.
  const int w = 512, h = 424;
  const seg::Intrinsics k{365, 365, 256, 212};
  const std::vector<seg::Box> scene = {seg::BoxOnFloor(-0.25f, 2.9f, 0.08f, 0.08f, 0.25f, 0.7f),
                                       seg::BoxOnFloor(0.0f, 3.0f, 0.08f, 0.08f, 0.25f, 0.7f),
                                       seg::BoxOnFloor(0.28f, 2.95f, 0.20f, 0.06f, 0.30f, 0.7f)};
  const auto depth = seg::RenderBoxes(w, h, k, 0.7f, scene);
  seg::Points full, quarter;
  seg::DepthToPoints(depth.data(), w, h, k, 1, 8000, &full);
  seg::DepthToPoints(depth.data(), w, h, k, 4, 8000, &quarter);
  const seg::Plane floor{{0, 1, 0}, 0.7f};
  const Eigen::Vector3f target(0.0f, -0.7f, 3.0f);
  seg::Points scratch, crop;
  std::vector<seg::ClusterStats> found;
  fmt::print(
      "synthetic Kinect v2 frame 512x424 ({} points), paper's scene at 3 m, {} repetitions\n",
      full.size(), reps);
  Row("deixis: object detection (crop first, floor known)",
      Time(reps,
           [&] {
             seg::DetectObjects(depth.data(), w, h, k, floor, target, {}, &scratch, &crop, &found);
             return found.size();
           }),
      "objects");
  seg::ObjectOptions organized;
  organized.method = seg::Method::kOrganized;
  seg::OrganizedScratch buffers;
  Row("deixis: object detection, organized (crop window, floor known)",
      Time(reps,
           [&] {
             seg::DetectObjects(depth.data(), w, h, k, floor, target, organized, &scratch, &crop,
                                &found, &buffers);
             return found.size();
           }),
      "objects");
  {
    // What the segmenter adds to every depth frame: the average of the still frames
    // (depth_average.h), on frames with the simulator's noise, and the organized step on that
    // average.
    std::vector<std::vector<uint16_t>> noisy(8, depth);
    uint64_t state = 5;
    for (auto& d : noisy) seg::AddKinectV2Noise(&d, &state);
    seg::DepthAverage average(8, 0.0015f);
    size_t next = 0;
    Row("deixis: average of still depth frames, per frame (512x424)",
        Time(reps,
             [&] {
               average.Add(noisy[next++ % noisy.size()].data(), w, h);
               return size_t{1};
             }),
        "frame");
    Row("deixis: organized on the average of 8 noisy frames",
        Time(reps,
             [&] {
               seg::DetectObjects(average.depth().data(), w, h, k, floor, target, organized,
                                  &scratch, &crop, &found, &buffers, average.frames().data());
               return found.size();
             }),
        "objects");
  }
  {
    auto fullcloud = ToPcl(full);
    Row("PCL fair: crop first, floor known, Euclidean clusters + hulls",
        Time(reps, [&] { return PclCropFirst(fullcloud, floor, target, 0.55f, 0.015f, 0.03f); }),
        "clusters");
  }
  auto cloud = ToPcl(full);
  Row("PCL: SAC + ExtractIndices + Euclidean clusters + hulls (full)",
      Time(std::max(5, reps / 10), [&] { return PclPipeline(cloud, 0.03f); }), "clusters");
  std::mt19937 rng(1);
  Row("deixis: floor calibration (every 4th pixel)",
      Time(reps,
           [&] {
             seg::DepthToPoints(depth.data(), w, h, k, 4, 8000, &quarter);
             auto fit = seg::FitPlane(quarter, {}, rng);
             return fit ? static_cast<size_t>(fit->inliers) : 0;
           }),
      "inliers");
  auto qcloud = ToPcl(quarter);
  Row("PCL: SACSegmentation on the same points", Time(reps, [&] { return PclPlane(qcloud); }),
      "inliers");

  // A real cloud: mOSD learn5 (Kinect, 640x480), target at the larger object.
  const std::string mosd = data + "/mosd_tabletop/learn5.pcd";
  if (std::filesystem::exists(mosd)) {
    ingest::Cloud c;
    if (ingest::LoadPcd(mosd, &c).ok()) {
      seg::Points pts;
      for (const auto& p : c.points)
        if (p.allFinite()) pts.push_back(p);
      seg::SegmentOptions opt;
      opt.ransac.max_tilt_deg = 90;
      opt.ransac.threshold_m = 0.015f;
      opt.tolerance_m = 0.02f;
      seg::SegmentResult r;
      if (!seg::Segment(pts, opt, rng, &r).ok()) return 1;
      const seg::Plane table = r.plane;
      const Eigen::Vector3f at =
          r.stats.empty() ? Eigen::Vector3f(0, 0, 0.6f) : r.stats[0].centroid;
      fmt::print("real cloud {} ({} points), target at its first object, {} repetitions\n", mosd,
                 pts.size(), reps);
      // The step as the segmenter does it, at the paper's r = 0.55 m, full resolution, no voxels.
      seg::OrganizedOptions oo;
      oo.focal_px = 525;
      oo.target = at;
      oo.radius_m = 0.55f;
      seg::OrganizedScratch buffers;
      std::vector<std::vector<int>> regions;
      Row("deixis: organized segmentation, r 0.55 m (plane known, 640x480 grid)",
          Time(reps,
               [&] {
                 seg::OrganizedClusters(c.points.data(), c.width, c.height, table, oo, &buffers,
                                        &regions);
                 return regions.size();
               }),
          "objects");
      Row("deixis: crop + Euclidean clusters, r 0.55 m (plane known)",
          Time(reps,
               [&] {
                 seg::CropAboveFloor(pts, at, 0.55f, table, 0.015f, &crop);
                 return seg::EuclideanClusters(crop, 0.02f, 50, 10000000).size();
               }),
          "objects");
      {
        auto pc = ToPcl(pts);
        Row("PCL fair: crop first r 0.55 m, plane known, Euclidean + hulls",
            Time(std::max(5, reps / 4),
                 [&] { return PclCropFirst(pc, table, at, 0.55f, 0.015f, 0.02f); }),
            "clusters");
      }
      Row("deixis: crop + clusters (plane known)",
          Time(reps,
               [&] {
                 seg::CropAboveFloor(pts, at, 0.3f, table, 0.015f, &crop);
                 return seg::EuclideanClusters(crop, 0.02f, 50, 10000000).size();
               }),
          "objects");
      Row("deixis: crop + 5 mm voxels + clusters (plane known)",
          Time(reps,
               [&] {
                 seg::CropAboveFloor(pts, at, 0.3f, table, 0.015f, &crop);
                 seg::VoxelDownsample(crop, 0.005f, &scratch);
                 return seg::EuclideanClusters(scratch, 0.02f, 10, 10000000).size();
               }),
          "objects");
      auto pc = ToPcl(pts);
      Row("PCL: SAC + ExtractIndices + Euclidean clusters + hulls (full)",
          Time(std::max(5, reps / 10), [&] { return PclPipeline(pc, 0.02f); }), "clusters");
      seg::SegmentOptions plane_only = opt;
      Row("deixis: plane (RANSAC) on the whole cloud",
          Time(reps,
               [&] {
                 auto fit = seg::FitPlane(pts, plane_only.ransac, rng);
                 return fit ? static_cast<size_t>(fit->inliers) : 0;
               }),
          "inliers");
      Row("PCL: SACSegmentation on the whole cloud",
          Time(std::max(5, reps / 4), [&] { return PclPlane(pc); }), "inliers");
    }
  } else {
    fmt::print("({} not found: real-cloud rows skipped)\n", mosd);
  }
  return 0;
}
