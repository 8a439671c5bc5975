// Segmentation scored against per-point labels (mOSD, ../shared/data/mosd_tabletop/PROVENANCE.md).
//
// mOSD labels: 0 no point, 1–9 the supporting table, 20 and up an object part (one decade per
// object; disjoint pieces of one object have different labels of its decade). A model-free method
// cannot know that two disjoint pieces belong together, so each distinct label >= 20 with at least
// `min_part_points` points is one part to find. With P a part and C a cluster:
//   found       some C holds >= `fraction` of P, and >= `fraction` of C is P (one cluster is the
//   part) under       not found; the cluster holding most of P holds >= half of it, but less than
//               `fraction` of that cluster is P (P was merged with something else)
//   over        not found, not under; two or more clusters each hold >= 10 % of P (P was split)
//   lost        none of these: most of P is in no cluster (taken for the plane, or fragments)
//   extra       a cluster that holds the most of no part, or less than half of the part it holds
//               most of: a fragment of a part, a piece of the table or the background
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "deploy/evaluation/lccp_baseline.h"
#include "graph/status.h"
#include "operators/cluster_segmenter/segment.h"

namespace deixis::eval {

struct SegScoreOptions {
  int min_part_points = 500;
  double fraction = 0.8;
};

struct PartResult {
  uint32_t label = 0;
  int points = 0;
  enum Outcome { kFound, kUnder, kOver, kLost } outcome = kLost;
  double recall = 0, precision = 0;  // of the cluster holding most of the part
};
const char* OutcomeName(PartResult::Outcome o);

struct SceneScore {
  std::string scene, category;
  std::vector<PartResult> parts;
  int clusters = 0, extra = 0;
  double plane_ms = 0, cluster_ms = 0;
  int Count(PartResult::Outcome o) const;
};

// Scores clusters (indices into `labels`) against the labels.
SceneScore ScoreClusters(const std::vector<uint32_t>& labels,
                         const std::vector<std::vector<int>>& clusters,
                         const SegScoreOptions& opt = {});

// The categories of a mOSD folder: the `| split | scene | category | ...` table of its
// PROVENANCE.md, or a file of `scene<TAB>category` lines. Scenes not listed are "uncategorised".
std::map<std::string, std::string> ReadCategories(const std::string& path);

// The mOSD options deixis uses on these table-top scenes: the dominant plane (the camera looks down
// at the table), 15 mm inliers, Kinect v1 focal length.
// The steady clock in ns: what the command line times segmentation with (SegmentOptions::clock_ns).
int64_t SteadyClockNs();
seg::SegmentOptions MosdOptions(seg::Method method);

// Segments and scores one labelled PCD file; with `lccp`, by PCL's supervoxels and LCCP on the
// plane `opt` finds (lccp_baseline.h) instead of `opt.method`.
Status ScoreScene(const std::string& pcd, const seg::SegmentOptions& opt, SceneScore* out,
                  const SegScoreOptions& score = {}, const LccpOptions* lccp = nullptr);

// Every `*.pcd` of `dir`, in name order (learn2 before learn10).
std::vector<std::string> ListScenes(const std::string& dir);

// The organized method's two parameters that were checked on the development scenes
// (results.md), chosen without the scenes they are scored on: `concave_deg` and `min_region_m2`
// (OrganizedOptions) over a grid, each scene scored with the pair chosen on the other scenes
// (leave-one-scene-out) and with the pair chosen on the other categories' scenes
// (leave-one-category-out: a kind of scene never seen).
struct HeldOutGrid {
  std::vector<float> concave_deg{15, 20, 25, 30, 35, 40};
  std::vector<float> min_region_cm2{2, 3, 4, 5, 6, 8};
  float default_concave_deg = 25, default_min_region_cm2 = 4;
};
// The choice on the scenes `use` selects, from `found[c][s]` and `extra[c][s]` (configuration c,
// scene s): the most parts found, then the fewest extra clusters, then the configuration nearest
// the defaults (in grid steps): what the parameters were set to from the sensor before any scene
// was scored. `configs` lists (concave index, min region index) per configuration.
size_t ChooseHeldOut(const std::vector<std::vector<int>>& found,
                     const std::vector<std::vector<int>>& extra,
                     const std::vector<std::pair<size_t, size_t>>& configs,
                     const std::pair<size_t, size_t>& defaults, const std::vector<bool>& use);
struct HeldOutResult {
  std::vector<std::pair<float, float>> configs;         // (concave_deg, min_region_cm2)
  std::vector<std::vector<SceneScore>> table;           // [configuration][scene]
  std::vector<size_t> without_scene, without_category;  // per scene: the configuration chosen
  size_t on_all = 0;                                    // chosen on every scene
};
// `scenes`: PCD paths; `categories`: scene stem -> category (ReadCategories).
Status HeldOutOrganized(const std::vector<std::string>& scenes,
                        const std::map<std::string, std::string>& categories,
                        const HeldOutGrid& grid, HeldOutResult* out);

}  // namespace deixis::eval
