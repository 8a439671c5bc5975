#include "deploy/segment_command.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "deploy/cli_support.h"
#include "deploy/evaluation/segmentation_eval.h"
#include "operators/cloud_io/cloud_io.h"
#include "operators/cluster_segmenter/segment.h"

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

// Every figure `segment` prints is in this frame.
constexpr const char* kFrame =
    "camera: metres, x right, y up, z forward (a PCD file's optical-frame y, which points down, is "
    "negated)";

int Segment(const SegmentArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  seg::Method method;
  if (!seg::ParseMethod(a.method, &method)) {
    std::fprintf(stderr, "deixis: --method must be euclidean or organized, not '%s'\n",
                 a.method.c_str());
    return 2;
  }
  seg::Points grid;
  int width = 0, height = 0;
  float focal = 525;
  const bool tiff = a.cloud.size() > 4 && (a.cloud.ends_with(".tiff") || a.cloud.ends_with(".tif"));
  if (tiff) {
    ingest::DepthImage img;
    if (Status st = ingest::LoadDepthTiff(a.cloud, &img); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
    seg::Intrinsics k = img.width == 512 ? seg::Intrinsics{365, 365, 256, 212}
                                         : seg::Intrinsics{525, 525, 319.5f, 239.5f};
    if (!a.intrinsics.empty()) {
      if (std::sscanf(a.intrinsics.c_str(), "%f,%f,%f,%f", &k.fx, &k.fy, &k.cx, &k.cy) != 4) {
        std::fprintf(stderr, "deixis: --intrinsics must be fx,fy,cx,cy\n");
        return 2;
      }
    }
    seg::DepthToGrid(img.depth_mm.data(), img.width, img.height, k, 10000, &grid);
    width = img.width, height = img.height, focal = k.fx;
  } else {
    ingest::Cloud c;
    if (Status st = ingest::LoadPcd(a.cloud, &c); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
    grid = std::move(c.points);
    width = c.width, height = c.height;
    if (!a.intrinsics.empty()) {
      float fy, cx, cy;
      if (std::sscanf(a.intrinsics.c_str(), "%f,%f,%f,%f", &focal, &fy, &cx, &cy) != 4) {
        std::fprintf(stderr, "deixis: --intrinsics must be fx,fy,cx,cy\n");
        return 2;
      }
    }
  }
  seg::SegmentOptions opt;
  opt.method = method;
  opt.clock_ns = eval::SteadyClockNs;
  opt.ransac.max_tilt_deg = static_cast<float>(a.max_tilt);
  opt.ransac.threshold_m = static_cast<float>(a.threshold);
  opt.min_height_m = static_cast<float>(a.threshold);
  opt.tolerance_m = static_cast<float>(a.tolerance);
  opt.min_points = a.min_points;
  opt.radius_m = static_cast<float>(a.radius);
  opt.organized.focal_px = focal;
  opt.organized.concave_deg = static_cast<float>(a.concave_deg);
  if (!a.target.empty()) {
    Eigen::Vector3f t;
    if (!Parse3(a.target, &t)) {
      std::fprintf(stderr, "deixis: --target must be X,Y,Z (m, camera space, y up)\n");
      return 2;
    }
    opt.target = t;
  }
  size_t finite = 0;
  for (const auto& p : grid) finite += p.allFinite();
  std::mt19937 rng(1);
  seg::SegmentResult r;
  if (Status st = seg::SegmentGrid(grid, width, height, opt, rng, &r); !st.ok()) {
    std::fprintf(stderr, "deixis: %s: %s\n", a.cloud.c_str(), st.message().c_str());
    return 1;
  }
  const double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu points (%dx%d); frame %s\n", a.cloud.c_str(), finite, width, height, kFrame);
  std::printf("plane %.3f %.3f %.3f %.3f (%d inliers, %.0f%%, %.3f m from the sensor)\n",
              r.plane.n.x(), r.plane.n.y(), r.plane.n.z(), r.plane.d, r.plane_inliers,
              100.0 * r.plane_inliers / std::max<size_t>(1, finite), std::fabs(r.plane.d));
  std::printf("%zu clusters above it%s (%s):\n", r.stats.size(),
              opt.target ? " near the target" : "", seg::MethodName(method));
  for (const auto& c : r.stats)
    std::printf(
        "  %6d points  centroid (%.3f, %.3f, %.3f)  hull %.4f m²  silhouette %.4f m²  size %.2f x "
        "%.2f x %.2f m\n",
        c.points, c.centroid.x(), c.centroid.y(), c.centroid.z(), c.hull_area, c.view_area,
        c.bbox_max.x() - c.bbox_min.x(), c.bbox_max.y() - c.bbox_min.y(),
        c.bbox_max.z() - c.bbox_min.z());
  std::printf("time: plane %.1f ms, clusters %.1f ms, total with loading %.1f ms\n", r.plane_ms,
              r.cluster_ms, total);
  if (!a.json.empty()) {
    nlohmann::json j{
        {"input", a.cloud},
        {"points", finite},
        {"width", width},
        {"height", height},
        {"frame", kFrame},
        {"method", seg::MethodName(method)},
        {"plane",
         {{"coefficients", {r.plane.n.x(), r.plane.n.y(), r.plane.n.z(), r.plane.d}},
          {"inliers", r.plane_inliers}}},
        {"time_ms", {{"plane", r.plane_ms}, {"clusters", r.cluster_ms}, {"total", total}}}};
    j["clusters"] = nlohmann::json::array();
    for (size_t i = 0; i < r.stats.size(); ++i) {
      const auto& c = r.stats[i];
      j["clusters"].push_back({{"centroid", V(c.centroid)},
                               {"hull_area_m2", c.hull_area},
                               {"view_area_m2", c.view_area},
                               {"bbox_min", V(c.bbox_min)},
                               {"bbox_max", V(c.bbox_max)},
                               {"points", c.points},
                               {"indices", r.clusters[i]}});
    }
    if (opt.target) j["target"] = V(*opt.target);
    if (!WriteJson(a.json, j)) return 1;
  }
  return 0;
}

namespace {

// segment-score --held-out: the organized method's two checked parameters chosen without the
// scenes they are scored on (eval::HeldOutOrganized), printed per category beside the defaults.
bool HeldOut(const std::vector<std::string>& scenes,
             const std::map<std::string, std::string>& categories, nlohmann::json* out) {
  eval::HeldOutGrid grid;
  eval::HeldOutResult r;
  if (Status st = eval::HeldOutOrganized(scenes, categories, grid, &r); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return false;
  }
  size_t def = 0;  // the defaults' configuration
  for (size_t k = 0; k < r.configs.size(); ++k)
    if (r.configs[k] ==
        std::pair<float, float>{grid.default_concave_deg, grid.default_min_region_cm2})
      def = k;
  struct Row {
    int scenes = 0, parts = 0, defaults = 0, on_all = 0, scene_out = 0, category_out = 0;
    int extra_scene_out = 0, extra_category_out = 0;
  };
  std::map<std::string, Row> rows;
  nlohmann::json per_scene = nlohmann::json::array();
  auto cfg = [&](size_t k) {
    return nlohmann::json{{"concave_deg", r.configs[k].first},
                          {"min_region_cm2", r.configs[k].second}};
  };
  for (size_t s = 0; s < scenes.size(); ++s) {
    const eval::SceneScore& d = r.table[def][s];
    const eval::SceneScore& so = r.table[r.without_scene[s]][s];
    const eval::SceneScore& co = r.table[r.without_category[s]][s];
    for (const std::string& key : {d.category, std::string("all")}) {
      Row& w = rows[key];
      ++w.scenes;
      w.parts += static_cast<int>(d.parts.size());
      w.defaults += d.Count(eval::PartResult::kFound);
      w.on_all += r.table[r.on_all][s].Count(eval::PartResult::kFound);
      w.scene_out += so.Count(eval::PartResult::kFound);
      w.category_out += co.Count(eval::PartResult::kFound);
      w.extra_scene_out += so.extra;
      w.extra_category_out += co.extra;
    }
    per_scene.push_back({{"scene", d.scene},
                         {"category", d.category},
                         {"parts", d.parts.size()},
                         {"found_defaults", d.Count(eval::PartResult::kFound)},
                         {"found_without_scene", so.Count(eval::PartResult::kFound)},
                         {"found_without_category", co.Count(eval::PartResult::kFound)},
                         {"chosen_without_scene", cfg(r.without_scene[s])},
                         {"chosen_without_category", cfg(r.without_category[s])}});
  }
  std::printf(
      "organized, held out: the crease angle (%zu values, %.0f-%.0f deg) and the smallest region "
      "(%zu values, %.0f-%.0f cm2) chosen without the scene scored, and without its category; "
      "chosen on all: %.0f deg, %.0f cm2\n",
      grid.concave_deg.size(), grid.concave_deg.front(), grid.concave_deg.back(),
      grid.min_region_cm2.size(), grid.min_region_cm2.front(), grid.min_region_cm2.back(),
      r.configs[r.on_all].first, r.configs[r.on_all].second);
  std::printf("  %-20s %6s %6s %10s %10s %14s %17s\n", "category", "scenes", "parts", "defaults",
              "on all", "without scene", "without category");
  nlohmann::json cats = nlohmann::json::object();
  auto print = [&](const std::string& name, const Row& w) {
    std::printf("  %-20s %6d %6d %10d %10d %8d (%3.0f%%) %11d (%3.0f%%)\n", name.c_str(), w.scenes,
                w.parts, w.defaults, w.on_all, w.scene_out,
                100.0 * w.scene_out / std::max(1, w.parts), w.category_out,
                100.0 * w.category_out / std::max(1, w.parts));
    cats[name] = {{"scenes", w.scenes},
                  {"parts", w.parts},
                  {"found_defaults", w.defaults},
                  {"found_on_all", w.on_all},
                  {"found_without_scene", w.scene_out},
                  {"found_without_category", w.category_out},
                  {"extra_without_scene", w.extra_scene_out},
                  {"extra_without_category", w.extra_category_out}};
  };
  for (const auto& [name, w] : rows)
    if (name != "all") print(name, w);
  print("all", rows["all"]);
  (*out)["held_out"] = {
      {"method", "organized"},
      {"grid", {{"concave_deg", grid.concave_deg}, {"min_region_cm2", grid.min_region_cm2}}},
      {"chosen_on_all", cfg(r.on_all)},
      {"categories", cats},
      {"scenes", per_scene}};
  return true;
}

}  // namespace

int SegmentScore(const SegmentScoreArgs& a) {
  // "lccp" is PCL's supervoxels + LCCP (lccp_baseline.h), a baseline scored beside deixis's two;
  // the default, "both", stays the two methods of the cluster_segmenter.
  std::vector<std::string> methods;
  if (a.method == "both")
    methods = {"euclidean", "organized"};
  else if (a.method == "all")
    methods = {"euclidean", "organized", "lccp"};
  else if (seg::Method m; a.method == "lccp" || seg::ParseMethod(a.method, &m))
    methods = {a.method};
  else {
    std::fprintf(stderr,
                 "deixis: --method must be euclidean, organized, lccp, both or all, not '%s'\n",
                 a.method.c_str());
    return 2;
  }
  const auto scenes = eval::ListScenes(a.dir);
  if (scenes.empty()) {
    std::fprintf(stderr, "deixis: %s: no .pcd scenes\n", a.dir.c_str());
    return 1;
  }
  const std::string cat_file = a.categories.empty() ? a.dir + "/PROVENANCE.md" : a.categories;
  const auto categories = eval::ReadCategories(cat_file);
  nlohmann::json out{
      {"dir", a.dir}, {"scenes", scenes.size()}, {"part_min_points", 500}, {"fraction", 0.8}};
  out["methods"] = nlohmann::json::object();
  for (const std::string& name : methods) {
    const bool lccp = name == "lccp";
    seg::Method m = seg::Method::kEuclidean;
    if (!lccp) seg::ParseMethod(name, &m);
    seg::SegmentOptions opt = eval::MosdOptions(m);
    opt.organized.concave_deg = static_cast<float>(a.concave_deg);
    const eval::LccpOptions lccp_opt;
    struct Row {
      int scenes = 0, parts = 0, found = 0, under = 0, over = 0, lost = 0, extra = 0;
    };
    std::map<std::string, Row> rows;
    std::vector<double> ms;
    nlohmann::json per_scene = nlohmann::json::array();
    for (const auto& path : scenes) {
      eval::SceneScore s;
      if (Status st = eval::ScoreScene(path, opt, &s, {}, lccp ? &lccp_opt : nullptr); !st.ok()) {
        std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
        return 1;
      }
      auto it = categories.find(s.scene);
      s.category = it == categories.end() ? "uncategorised" : it->second;
      for (const std::string& key : {s.category, std::string("all")}) {
        Row& r = rows[key];
        ++r.scenes;
        r.parts += static_cast<int>(s.parts.size());
        r.found += s.Count(eval::PartResult::kFound);
        r.under += s.Count(eval::PartResult::kUnder);
        r.over += s.Count(eval::PartResult::kOver);
        r.lost += s.Count(eval::PartResult::kLost);
        r.extra += s.extra;
      }
      ms.push_back(s.cluster_ms);
      nlohmann::json js{{"scene", s.scene},
                        {"category", s.category},
                        {"clusters", s.clusters},
                        {"extra", s.extra},
                        {"found", s.Count(eval::PartResult::kFound)},
                        {"parts", s.parts.size()},
                        {"cluster_ms", s.cluster_ms}};
      js["part_results"] = nlohmann::json::array();
      for (const auto& p : s.parts)
        js["part_results"].push_back({{"label", p.label},
                                      {"points", p.points},
                                      {"outcome", eval::OutcomeName(p.outcome)},
                                      {"recall", p.recall},
                                      {"precision", p.precision}});
      per_scene.push_back(js);
      if (a.per_scene) {
        std::printf("  %-10s %-18s %d/%zu found, %d clusters, %d extra:", s.scene.c_str(),
                    s.category.c_str(), s.Count(eval::PartResult::kFound), s.parts.size(),
                    s.clusters, s.extra);
        for (const auto& p : s.parts)
          if (p.outcome != eval::PartResult::kFound)
            std::printf(" %u %s (%.2f/%.2f)", p.label, eval::OutcomeName(p.outcome), p.recall,
                        p.precision);
        std::printf("\n");
      }
    }
    std::sort(ms.begin(), ms.end());
    std::printf(
        "%s (%s): labelled parts of >= 500 points found as one cluster (>= 80%% of the part in it, "
        ">= 80%% of it the part)\n",
        name.c_str(),
        lccp ? "PCL's supervoxels and LCCP, sanity criterion, segments of >= 3 supervoxels"
        : m == seg::Method::kOrganized ? "depth jumps and concave creases on the grid"
                                       : "the paper's Euclidean clustering, d_th 0.02 m");
    std::printf("  %-20s %6s %14s %6s %6s %6s %14s\n", "category", "scenes", "found", "under",
                "over", "lost", "extra/scene");
    nlohmann::json jm{{"categories", nlohmann::json::object()}, {"scenes", per_scene}};
    auto print = [&](const std::string& name, const Row& r) {
      std::printf("  %-20s %6d %4d/%-4d %3.0f%% %6d %6d %6d %8d (%.2f)\n", name.c_str(), r.scenes,
                  r.found, r.parts, 100.0 * r.found / std::max(1, r.parts), r.under, r.over, r.lost,
                  r.extra, double(r.extra) / std::max(1, r.scenes));
      jm["categories"][name] = {{"scenes", r.scenes}, {"parts", r.parts}, {"found", r.found},
                                {"under", r.under},   {"over", r.over},   {"lost", r.lost},
                                {"extra", r.extra}};
    };
    for (const auto& [name, r] : rows)
      if (name != "all") print(name, r);
    print("all", rows["all"]);
    std::printf("  clustering time per scene (plane known): median %.1f ms, max %.1f ms\n",
                ms[ms.size() / 2], ms.back());
    jm["cluster_ms_median"] = ms[ms.size() / 2];
    out["methods"][name] = jm;
  }
  if (a.held_out && !HeldOut(scenes, categories, &out)) return 1;
  if (!a.json.empty()) {
    if (!WriteJson(a.json, out)) return 1;
  }
  return 0;
}

}  // namespace deixis::cli
