// The one translation unit with PCL's supervoxels and LCCP (the algorithms' templates come
// instantiated from Debian's libpcl_segmentation; only the containers are instantiated here).
#include "deploy/evaluation/lccp_baseline.h"

#include <fmt/format.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace deixis::eval {

Status LccpGrid(const seg::Points& grid, int width, int height,
                const seg::SegmentOptions& plane_opt, const LccpOptions& opt, std::mt19937& rng,
                seg::SegmentResult* out) {
  if (width <= 0 || height <= 0 || static_cast<size_t>(width) * height != grid.size())
    return InvalidArgument(fmt::format("a {}x{} grid needs {} points, not {}", width, height,
                                       static_cast<size_t>(width) * height, grid.size()));
  if (!(opt.voxel_m > 0) || !(opt.seed_m >= opt.voxel_m))
    return InvalidArgument("LCCP: the seed resolution must be at least the voxel resolution > 0");
  // The plane, exactly as deixis's own methods find it (their clusters are not used).
  seg::SegmentOptions po = plane_opt;
  po.method = seg::Method::kEuclidean;
  seg::SegmentResult plane;
  DEIXIS_RETURN_IF_ERROR(seg::SegmentGrid(grid, width, height, po, rng, &plane));
  *out = {};
  out->plane = plane.plane;
  out->plane_inliers = plane.plane_inliers;
  out->plane_ms = plane.plane_ms;
  const double t0 = plane_opt.clock_ns != nullptr ? plane_opt.clock_ns() / 1e6 : 0.0;

  using PointT = pcl::PointXYZRGBA;
  // make_shared, not `Ptr(new PointCloud)`: the latter would instantiate here the deleter of a
  // shared_ptr<PointCloud> that PCL's library also uses for the clouds it allocates itself, and
  // the executable's copy would then free them. Debian's PCL is C++14, where Eigen gives a
  // PointCloud its own operator new (aligned_malloc); under this project's C++20 Eigen leaves it to
  // the global operator, and AddressSanitizer reports the mismatch (malloc vs operator delete).
  auto cloud = std::make_shared<pcl::PointCloud<PointT>>();
  cloud->width = static_cast<uint32_t>(width);
  cloud->height = static_cast<uint32_t>(height);
  cloud->is_dense = false;
  cloud->points.resize(grid.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  size_t above = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    PointT& p = cloud->points[i];
    p.rgba = 0xFF808080u;  // no colour: color_importance is 0
    if (grid[i].allFinite() && out->plane.Distance(grid[i]) > plane_opt.min_height_m) {
      p.x = grid[i].x(), p.y = grid[i].y(), p.z = grid[i].z();
      ++above;
    } else {
      p.x = p.y = p.z = nan;
    }
  }
  if (above == 0) return OkStatus();

  // An organized cloud: PCL's default then voxelizes in the camera's depth-scaled frame
  // (SupervoxelClustering's single camera transform), as it does for a Kinect cloud.
  pcl::SupervoxelClustering<PointT> sv(opt.voxel_m, opt.seed_m);
  sv.setInputCloud(cloud);
  sv.setColorImportance(opt.color_importance);
  sv.setSpatialImportance(opt.spatial_importance);
  sv.setNormalImportance(opt.normal_importance);
  std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> supervoxels;
  sv.extract(supervoxels);
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  sv.getSupervoxelAdjacency(adjacency);
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = sv.getLabeledCloud();
  if (!supervoxels.empty()) {
    pcl::LCCPSegmentation<PointT> lccp;
    lccp.setConcavityToleranceThreshold(opt.concavity_deg);
    lccp.setSanityCheck(opt.sanity_check);
    lccp.setSmoothnessCheck(opt.smoothness_check, opt.voxel_m, opt.seed_m, opt.smoothness);
    lccp.setKFactor(opt.k_factor);
    lccp.setInputSupervoxels(supervoxels, adjacency);
    lccp.setMinSegmentSize(opt.min_segment_supervoxels);
    lccp.segment();
    lccp.relabelCloud(*labelled);
  }
  if (labelled->size() != grid.size())
    return Internal(fmt::format("LCCP: {} labels for {} points", labelled->size(), grid.size()));
  std::map<uint32_t, std::vector<int>> by_label;
  for (size_t i = 0; i < labelled->size(); ++i)
    if (const uint32_t l = (*labelled)[i].label; l != 0 && std::isfinite(cloud->points[i].z))
      by_label[l].push_back(static_cast<int>(i));
  for (auto& [label, c] : by_label)
    if (static_cast<int>(c.size()) >= plane_opt.min_points) out->clusters.push_back(std::move(c));
  out->cluster_ms = (plane_opt.clock_ns != nullptr ? plane_opt.clock_ns() / 1e6 : 0.0) - t0;
  return OkStatus();
}

}  // namespace deixis::eval
