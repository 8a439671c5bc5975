#include "deploy/evaluation/segmentation_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "operators/cloud_io/cloud_io.h"

namespace deixis::eval {

const char* OutcomeName(PartResult::Outcome o) {
  switch (o) {
    case PartResult::kFound:
      return "found";
    case PartResult::kUnder:
      return "under-segmented";
    case PartResult::kOver:
      return "over-segmented";
    case PartResult::kLost:
      return "lost";
  }
  return "?";
}

int SceneScore::Count(PartResult::Outcome o) const {
  return static_cast<int>(std::count_if(parts.begin(), parts.end(),
                                        [o](const PartResult& p) { return p.outcome == o; }));
}

SceneScore ScoreClusters(const std::vector<uint32_t>& labels,
                         const std::vector<std::vector<int>>& clusters,
                         const SegScoreOptions& opt) {
  SceneScore s;
  s.clusters = static_cast<int>(clusters.size());
  std::map<uint32_t, int> part_size;
  for (uint32_t l : labels)
    if (l >= 20) ++part_size[l];
  // overlap[k][label]: points of cluster k with that label.
  std::vector<std::map<uint32_t, int>> overlap(clusters.size());
  for (size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) ++overlap[k][labels[static_cast<size_t>(i)]];
  std::vector<bool> accounted(clusters.size(), false);  // the cluster holding most of some part
  for (const auto& [label, size] : part_size) {
    if (size < opt.min_part_points) continue;
    PartResult p;
    p.label = label;
    p.points = size;
    int best = -1, best_in = 0, holding = 0;
    for (size_t k = 0; k < clusters.size(); ++k) {
      auto it = overlap[k].find(label);
      const int in = it == overlap[k].end() ? 0 : it->second;
      if (in >= 0.1 * size) ++holding;
      if (in > best_in) best_in = in, best = static_cast<int>(k);
    }
    if (best >= 0) {
      if (2 * best_in >= size) accounted[static_cast<size_t>(best)] = true;
      p.recall = double(best_in) / size;
      p.precision = double(best_in) / clusters[static_cast<size_t>(best)].size();
    }
    if (p.recall >= opt.fraction && p.precision >= opt.fraction)
      p.outcome = PartResult::kFound;
    else if (p.recall >= 0.5 && p.precision < opt.fraction)
      p.outcome = PartResult::kUnder;
    else if (holding >= 2)
      p.outcome = PartResult::kOver;
    else
      p.outcome = PartResult::kLost;
    s.parts.push_back(p);
  }
  s.extra = static_cast<int>(std::count(accounted.begin(), accounted.end(), false));
  return s;
}

std::map<std::string, std::string> ReadCategories(const std::string& path) {
  std::map<std::string, std::string> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (!line.empty() && line[0] == '|') {
      // | split | scene | category | ...
      std::vector<std::string> cells;
      std::stringstream ss(line.substr(1));
      std::string c;
      while (std::getline(ss, c, '|')) {
        c.erase(0, c.find_first_not_of(' '));
        c.erase(c.find_last_not_of(' ') + 1);
        cells.push_back(c);
      }
      if (cells.size() >= 3 && (cells[0] == "dev" || cells[0] == "test") && !cells[1].empty())
        out[cells[1]] = cells[2];
    } else if (auto tab = line.find('\t'); tab != std::string::npos) {
      out[line.substr(0, tab)] = line.substr(tab + 1);
    }
  }
  return out;
}

int64_t SteadyClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

seg::SegmentOptions MosdOptions(seg::Method method) {
  seg::SegmentOptions o;
  o.method = method;
  o.clock_ns = SteadyClockNs;
  o.ransac.max_tilt_deg = 90;
  o.ransac.threshold_m = 0.015f;
  o.min_height_m = 0.015f;
  o.tolerance_m = 0.02f;
  o.min_points = 50;
  o.organized.focal_px = 525;
  return o;
}

Status ScoreScene(const std::string& pcd, const seg::SegmentOptions& opt, SceneScore* out,
                  const SegScoreOptions& score, const LccpOptions* lccp) {
  ingest::Cloud c;
  if (Status st = ingest::LoadPcd(pcd, &c); !st.ok()) return st;
  if (c.labels.size() != c.points.size())
    return InvalidArgument(fmt::format("{}: no `label` field", pcd));
  std::mt19937 rng(1);
  seg::SegmentResult r;
  if (Status st = lccp != nullptr ? LccpGrid(c.points, c.width, c.height, opt, *lccp, rng, &r)
                                  : seg::SegmentGrid(c.points, c.width, c.height, opt, rng, &r);
      !st.ok())
    return Status(st.code(), fmt::format("{}: {}", pcd, st.message()));
  *out = ScoreClusters(c.labels, r.clusters, score);
  out->scene = std::filesystem::path(pcd).stem().string();
  out->plane_ms = r.plane_ms;
  out->cluster_ms = r.cluster_ms;
  return OkStatus();
}

size_t ChooseHeldOut(const std::vector<std::vector<int>>& found,
                     const std::vector<std::vector<int>>& extra,
                     const std::vector<std::pair<size_t, size_t>>& configs,
                     const std::pair<size_t, size_t>& defaults, const std::vector<bool>& use) {
  size_t best = 0;
  std::tuple<int, int, long> best_key{-1, 0, 0};
  for (size_t c = 0; c < configs.size(); ++c) {
    int f = 0, x = 0;
    for (size_t s = 0; s < use.size(); ++s)
      if (use[s]) f += found[c][s], x += extra[c][s];
    const long steps =
        std::labs(static_cast<long>(configs[c].first) - static_cast<long>(defaults.first)) +
        std::labs(static_cast<long>(configs[c].second) - static_cast<long>(defaults.second));
    const std::tuple<int, int, long> key{f, -x, -steps};
    if (key > best_key) best_key = key, best = c;
  }
  return best;
}

Status HeldOutOrganized(const std::vector<std::string>& scenes,
                        const std::map<std::string, std::string>& categories,
                        const HeldOutGrid& grid, HeldOutResult* out) {
  *out = {};
  std::vector<std::pair<size_t, size_t>> idx;
  for (size_t i = 0; i < grid.concave_deg.size(); ++i)
    for (size_t j = 0; j < grid.min_region_cm2.size(); ++j) {
      idx.push_back({i, j});
      out->configs.push_back({grid.concave_deg[i], grid.min_region_cm2[j]});
    }
  auto nearest = [](const std::vector<float>& v, float x) {
    size_t k = 0;
    for (size_t i = 1; i < v.size(); ++i)
      if (std::fabs(v[i] - x) < std::fabs(v[k] - x)) k = i;
    return k;
  };
  if (idx.empty() || scenes.empty())
    return InvalidArgument("held-out choice: no scenes or no grid");
  const std::pair<size_t, size_t> defaults{
      nearest(grid.concave_deg, grid.default_concave_deg),
      nearest(grid.min_region_cm2, grid.default_min_region_cm2)};
  out->table.assign(idx.size(), std::vector<SceneScore>(scenes.size()));
  std::vector<std::vector<int>> found(idx.size(), std::vector<int>(scenes.size()));
  std::vector<std::vector<int>> extra = found;
  std::vector<std::string> cat(scenes.size());
  for (size_t s = 0; s < scenes.size(); ++s) {
    ingest::Cloud c;  // read once, segmented with every configuration
    if (Status st = ingest::LoadPcd(scenes[s], &c); !st.ok()) return st;
    if (c.labels.size() != c.points.size())
      return InvalidArgument(fmt::format("{}: no `label` field", scenes[s]));
    const std::string stem = std::filesystem::path(scenes[s]).stem().string();
    auto it = categories.find(stem);
    cat[s] = it == categories.end() ? "uncategorised" : it->second;
    for (size_t k = 0; k < idx.size(); ++k) {
      seg::SegmentOptions opt = MosdOptions(seg::Method::kOrganized);
      opt.organized.concave_deg = out->configs[k].first;
      opt.organized.min_region_m2 = out->configs[k].second * 1e-4f;
      std::mt19937 rng(1);
      seg::SegmentResult r;
      if (Status st = seg::SegmentGrid(c.points, c.width, c.height, opt, rng, &r); !st.ok())
        return Status(st.code(), fmt::format("{}: {}", scenes[s], st.message()));
      SceneScore& sc = out->table[k][s];
      sc = ScoreClusters(c.labels, r.clusters);
      sc.scene = stem;
      sc.category = cat[s];
      found[k][s] = sc.Count(PartResult::kFound);
      extra[k][s] = sc.extra;
    }
  }
  out->on_all = ChooseHeldOut(found, extra, idx, defaults, std::vector<bool>(scenes.size(), true));
  for (size_t s = 0; s < scenes.size(); ++s) {
    std::vector<bool> others(scenes.size()), other_kinds(scenes.size());
    for (size_t t = 0; t < scenes.size(); ++t) {
      others[t] = t != s;
      other_kinds[t] = cat[t] != cat[s];
    }
    out->without_scene.push_back(ChooseHeldOut(found, extra, idx, defaults, others));
    out->without_category.push_back(ChooseHeldOut(found, extra, idx, defaults, other_kinds));
  }
  return OkStatus();
}

std::vector<std::string> ListScenes(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".pcd") out.push_back(e.path().string());
  // Natural order: the number in the name counts.
  auto key = [](const std::string& p) {
    const std::string stem = std::filesystem::path(p).stem().string();
    const size_t d = stem.find_first_of("0123456789");
    return std::make_pair(stem.substr(0, d),
                          d == std::string::npos ? -1L : std::atol(stem.c_str() + d));
  };
  std::sort(out.begin(), out.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  return out;
}

}  // namespace deixis::eval
