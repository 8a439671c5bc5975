#include "deploy/segment_command.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "operators/cluster_segmenter/segment.h"
#include "operators/depth_ingest/cloud_io.h"

namespace deixis::cli {
namespace {

nlohmann::json V(const Eigen::Vector3f& v) { return {v.x(), v.y(), v.z()}; }

bool Parse3(const std::string& s, Eigen::Vector3f* v) {
  float x, y, z;
  if (std::sscanf(s.c_str(), "%f,%f,%f", &x, &y, &z) != 3) return false;
  *v = {x, y, z};
  return true;
}

}  // namespace

int Segment(const SegmentArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  seg::Points pts;
  const bool tiff = a.cloud.size() > 4 && (a.cloud.ends_with(".tiff") || a.cloud.ends_with(".tif"));
  if (tiff) {
    ingest::DepthImage img;
    if (Status st = ingest::LoadDepthTiff(a.cloud, &img); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
    seg::Intrinsics k = img.width == 512 ? seg::Intrinsics{365, 365, 256, 212} : seg::Intrinsics{525, 525, 319.5f, 239.5f};
    if (!a.intrinsics.empty()) {
      if (std::sscanf(a.intrinsics.c_str(), "%f,%f,%f,%f", &k.fx, &k.fy, &k.cx, &k.cy) != 4) {
        std::fprintf(stderr, "deixis: --intrinsics must be fx,fy,cx,cy\n");
        return 2;
      }
    }
    seg::DepthToPoints(img.depth_mm.data(), img.width, img.height, k, 1, 10000, &pts);
  } else {
    ingest::Cloud c;
    if (Status st = ingest::LoadPcd(a.cloud, &c); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
    for (const auto& p : c.points)
      if (p.allFinite()) pts.push_back(p);
  }
  seg::SegmentOptions opt;
  opt.ransac.max_tilt_deg = static_cast<float>(a.max_tilt);
  opt.ransac.threshold_m = static_cast<float>(a.threshold);
  opt.min_height_m = static_cast<float>(a.threshold);
  opt.tolerance_m = static_cast<float>(a.tolerance);
  opt.min_points = a.min_points;
  opt.radius_m = static_cast<float>(a.radius);
  if (!a.target.empty()) {
    Eigen::Vector3f t;
    if (!Parse3(a.target, &t)) {
      std::fprintf(stderr, "deixis: --target must be X,Y,Z (m, camera space, y up)\n");
      return 2;
    }
    opt.target = t;
  }
  std::mt19937 rng(1);
  seg::SegmentResult r;
  if (Status st = seg::Segment(pts, opt, rng, &r); !st.ok()) {
    std::fprintf(stderr, "deixis: %s: %s\n", a.cloud.c_str(), st.message().c_str());
    return 1;
  }
  const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu points; plane %.3f %.3f %.3f %.3f (%d inliers, %.0f%%, %.3f m from the sensor)\n",
              a.cloud.c_str(), pts.size(), r.plane.n.x(), r.plane.n.y(), r.plane.n.z(), r.plane.d, r.plane_inliers,
              100.0 * r.plane_inliers / std::max<size_t>(1, pts.size()), std::fabs(r.plane.d));
  std::printf("%zu clusters above it%s:\n", r.stats.size(), opt.target ? " near the target" : "");
  for (const auto& c : r.stats)
    std::printf("  %6d points  centroid (%.3f, %.3f, %.3f)  hull %.4f m²  size %.2f x %.2f x %.2f m\n", c.points,
                c.centroid.x(), c.centroid.y(), c.centroid.z(), c.hull_area, c.bbox_max.x() - c.bbox_min.x(),
                c.bbox_max.y() - c.bbox_min.y(), c.bbox_max.z() - c.bbox_min.z());
  std::printf("time: plane %.1f ms, clusters %.1f ms, total with loading %.1f ms\n", r.plane_ms, r.cluster_ms, total);
  if (!a.json.empty()) {
    nlohmann::json j{{"input", a.cloud}, {"points", pts.size()},
                     {"plane", {{"coefficients", {r.plane.n.x(), r.plane.n.y(), r.plane.n.z(), r.plane.d}},
                                {"inliers", r.plane_inliers}}},
                     {"time_ms", {{"plane", r.plane_ms}, {"clusters", r.cluster_ms}, {"total", total}}}};
    j["clusters"] = nlohmann::json::array();
    for (const auto& c : r.stats)
      j["clusters"].push_back({{"centroid", V(c.centroid)}, {"hull_area_m2", c.hull_area},
                               {"bbox_min", V(c.bbox_min)}, {"bbox_max", V(c.bbox_max)}, {"points", c.points}});
    if (opt.target) j["target"] = V(*opt.target);
    std::ofstream f(a.json);
    f << j.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "deixis: cannot write %s\n", a.json.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace deixis::cli
