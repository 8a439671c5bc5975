// Segmentation on real clouds: the mOSD table-top scenes scored against their per-point labels,
// and PCL's floor scenes checked against what inspection of them shows.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "deploy/evaluation/segmentation_eval.h"
#include "operators/cloud_io/cloud_io.h"
#include "operators/cluster_segmenter/segment.h"
#include "tests/operators/data_dir.h"

namespace deixis {
namespace {

// ---- hostile files: each is a clear error, never a crash or a gigabyte allocation ----

std::string TempFile(const std::string& name, const std::string& bytes) {
  const auto dir = std::filesystem::temp_directory_path() / "deixis-tests";
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path.string();
}

std::string LoadError(const std::string& path) {
  ingest::Cloud c;
  Status st = ingest::LoadPcd(path, &c);
  return st.ok() ? "" : st.message();
}

const char* kHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT "
    "1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

// PCL's reader crashed (SIGSEGV) on these, or allocated what the header declared.
TEST(HostileClouds, EmptyRandomFolderAndLyingHeadersAreClearErrors) {
  EXPECT_NE(LoadError(TempFile("empty.pcd", "")).find("no DATA line"), std::string::npos);
  std::string noise(3000, '\0');
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<char>((i * 2654435761u) >> 13);
  EXPECT_NE(LoadError(TempFile("noise.pcd", noise)).find("not a valid PCD file"),
            std::string::npos);
  EXPECT_NE(LoadError(std::filesystem::temp_directory_path().string()).find("is a folder"),
            std::string::npos);
  auto with = [](std::string h, const std::string& from, const std::string& to) {
    h.replace(h.find(from), from.size(), to);
    return h;
  };
  const std::string two_points(24, '\0');
  EXPECT_TRUE(
      LoadError(TempFile("ok.pcd", std::string(kHeader) + "DATA binary\n" + two_points)).empty());
  EXPECT_NE(LoadError(TempFile("w.pcd", with(kHeader, "WIDTH 2", "WIDTH 2147483647") +
                                            "DATA binary\n" + two_points))
                .find("WIDTH x HEIGHT"),
            std::string::npos);
  EXPECT_NE(LoadError(TempFile("neg.pcd",
                               with(kHeader, "WIDTH 2", "WIDTH -5") + "DATA binary\n" + two_points))
                .find("WIDTH is not one non-negative integer"),
            std::string::npos);
  EXPECT_NE(LoadError(TempFile("count.pcd", with(kHeader, "COUNT 1 1 1", "COUNT 1000000000 1 1") +
                                                "DATA binary\n" + two_points))
                .find("SIZE or COUNT"),
            std::string::npos);
  EXPECT_NE(LoadError(TempFile("short.pcd",
                               std::string(kHeader) + "DATA binary\n" + two_points.substr(0, 10)))
                .find("24 bytes of points declared, 10 in the file"),
            std::string::npos);
  const std::string zero_sizes(8, '\0');
  EXPECT_NE(LoadError(TempFile("zero.pcd", std::string(kHeader) + "DATA binary_compressed\n" +
                                               zero_sizes + "abcd"))
                .find("compressed size 0"),
            std::string::npos);
  std::string huge = std::string("\x04\0\0\0", 4) + std::string("\xff\xff\xff\xff", 4) + "abcd";
  EXPECT_NE(
      LoadError(TempFile("huge.pcd", std::string(kHeader) + "DATA binary_compressed\n" + huge))
          .find("uncompressed size 4294967295"),
      std::string::npos);
}

seg::SegmentOptions Options() {
  seg::SegmentOptions o;
  o.ransac.max_tilt_deg = 90;  // the dominant plane: these cameras look down at the table
  o.ransac.threshold_m = 0.015f;
  o.min_height_m = 0.015f;
  o.tolerance_m = 0.02f;
  o.min_points = 50;
  return o;
}

struct Scores {
  double plane_precision, plane_recall;
  std::map<int, std::pair<double, double>>
      objects;                          // object -> (precision, recall) of its best cluster
  std::map<int, int> clusters_holding;  // object -> clusters holding > 10% of it
};

Scores ScoreMosd(const std::string& path) {
  ingest::Cloud c;
  Status st = ingest::LoadPcd(path, &c);
  EXPECT_TRUE(st.ok()) << st.message();
  seg::Points pts;
  std::vector<int> label;  // 1 table, k >= 2 object k, 0 none
  for (size_t i = 0; i < c.points.size(); ++i) {
    if (!c.points[i].allFinite()) continue;
    pts.push_back(c.points[i]);
    const uint32_t l = c.labels[i];
    label.push_back(l == 0 ? 0 : l < 10 ? 1 : static_cast<int>(l / 10));
  }
  std::mt19937 rng(1);
  seg::SegmentResult r;
  st = seg::Segment(pts, Options(), rng, &r);
  EXPECT_TRUE(st.ok()) << st.message();
  Scores s{};
  int tp = 0, plane_pred = 0, plane_true = 0;
  std::map<int, int> object_size;
  for (size_t i = 0; i < pts.size(); ++i) {
    const bool pred = std::fabs(r.plane.Distance(pts[i])) <= 0.015f;
    plane_pred += pred;
    plane_true += label[i] == 1;
    tp += pred && label[i] == 1;
    if (label[i] >= 2) ++object_size[label[i]];
  }
  s.plane_precision = double(tp) / plane_pred;
  s.plane_recall = double(tp) / plane_true;
  for (const auto& [obj, size] : object_size) {
    int best = -1, best_in = 0, holding = 0;
    for (size_t k = 0; k < r.clusters.size(); ++k) {
      int in = 0;
      for (int i : r.clusters[k]) in += label[i] == obj;
      if (in > 0.1 * size) ++holding;
      if (in > best_in) {
        best_in = in;
        best = static_cast<int>(k);
      }
    }
    const double precision = best < 0 ? 0 : double(best_in) / r.clusters[best].size();
    s.objects[obj] = {precision, double(best_in) / size};
    s.clusters_holding[obj] = holding;
  }
  return s;
}

// The table found as the plane, and each labelled object as one cluster, except where Euclidean
// clustering cannot: in learn30 ("occluded objects") object 3 is seen as two pieces 8 cm apart on
// either side of object 2 in front of it, and no distance threshold joins them without also
// joining one to the occluder (0.02-0.03 m: two pieces; 0.04 m and up: one piece merged with
// object 2). That split is asserted as it is, so that a change shows. The floors are what this
// implementation reached when written, less a margin; the figures are printed.
TEST(Mosd, EveryLabelledObjectIsOneClusterAndTheTableIsThePlane) {
  DEIXIS_REQUIRE_DATA(dir, "mosd_tabletop");
  const std::map<std::string, int> objects = {{"learn5", 2}, {"learn30", 2}, {"learn40", 3}};
  for (const auto& [scene, count] : objects) {
    Scores s = ScoreMosd(dir + "/" + scene + ".pcd");
    std::printf("%s: plane precision %.3f recall %.3f\n", scene.c_str(), s.plane_precision,
                s.plane_recall);
    EXPECT_GE(s.plane_precision, 0.95) << scene;
    EXPECT_GE(s.plane_recall, 0.95) << scene;
    ASSERT_EQ(static_cast<int>(s.objects.size()), count) << scene;
    for (const auto& [obj, pr] : s.objects) {
      std::printf("  object %d: precision %.3f recall %.3f, clusters holding >10%%: %d\n", obj,
                  pr.first, pr.second, s.clusters_holding[obj]);
      const bool occluded = scene == "learn30" && obj == 3;
      EXPECT_EQ(s.clusters_holding[obj], occluded ? 2 : 1) << scene << " object " << obj;
      EXPECT_GE(pr.first, 0.90) << scene << " object " << obj;
      EXPECT_GE(pr.second, occluded ? 0.5 : 0.80) << scene << " object " << obj;
    }
  }
}

// PCL's carpet floor scene: by inspection (PROVENANCE and a look at the cloud) the floor is 0.71 m
// under the camera and holds 73% of the points; on it a laptop (about 38 x 28 cm) and a cardboard
// box (about 21 x 24 cm) in the foreground, under 1 m away.
TEST(FloorScenes, TheCarpetFloorAndItsTwoForegroundObjects) {
  DEIXIS_REQUIRE_DATA(dir, "pcl_floor_scenes");
  ingest::Cloud c;
  Status st = ingest::LoadPcd(dir + "/grabber_sequences/pcd/frame_20121214T142255.814212.pcd", &c);
  ASSERT_TRUE(st.ok()) << st.message();
  seg::Points pts;
  for (const auto& p : c.points)
    if (p.allFinite()) pts.push_back(p);
  EXPECT_EQ(pts.size(), 271575u);
  std::mt19937 rng(1);
  seg::SegmentResult r;
  ASSERT_TRUE(seg::Segment(pts, Options(), rng, &r).ok());
  EXPECT_NEAR(std::fabs(r.plane.d), 0.71, 0.02);
  EXPECT_NEAR(double(r.plane_inliers) / pts.size(), 0.73, 0.03);
  int foreground = 0;
  for (const auto& s : r.stats)
    if (s.centroid.z() < 1.0f && s.points > 5000) ++foreground;
  EXPECT_EQ(foreground, 2);
}

// The depth TIFF of the same scene back-projects onto the same floor.
TEST(FloorScenes, TheDepthImageGivesTheSameFloor) {
  DEIXIS_REQUIRE_DATA(dir, "pcl_floor_scenes");
  ingest::DepthImage img;
  Status st = ingest::LoadDepthTiff(
      dir + "/grabber_sequences/tiff/frame_20121214T142255.814212_depth.tiff", &img);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_EQ(img.width, 640);
  seg::Points pts;
  seg::DepthToPoints(img.depth_mm.data(), img.width, img.height, {525, 525, 320, 240}, 1, 10000,
                     &pts);
  std::mt19937 rng(1);
  seg::SegmentResult r;
  ASSERT_TRUE(seg::Segment(pts, Options(), rng, &r).ok());
  EXPECT_NEAR(std::fabs(r.plane.d), 0.71, 0.02);
}

// The organized segmentation on every development scene of mOSD, scored as PROVENANCE.md says (a
// labelled part found when one cluster holds >= 80 % of it and is >= 80 % the part): a regression
// floor, the figures when this was written (deixis segment-score ../shared/data/mosd_tabletop).
// Of the 51 parts it misses four: three parts of two plastic pots within the 1.5 cm height
// threshold of the table (learn36's open pot's inside floor, learn40's upside-down pot's two
// handles at its rim), which take them for the table; and learn36's pot's left handle (892
// points), labelled apart and joined to the pot.
TEST(Mosd, TheOrganizedSegmentationFindsTheLabelledPartsOfEveryDevelopmentScene) {
  DEIXIS_REQUIRE_DATA(dir, "mosd_tabletop");
  const std::map<std::string, int> floor = {
      // parts found, at least
      {"learn0", 2},  {"learn5", 2},  {"learn8", 2},  {"learn16", 3}, {"learn17", 2},
      {"learn20", 2}, {"learn24", 3}, {"learn25", 2}, {"learn28", 3}, {"learn30", 3},
      {"learn32", 3}, {"learn33", 7}, {"learn36", 5}, {"learn40", 3}, {"learn44", 4}};
  int found = 0, parts = 0, extra = 0, euclidean_found = 0;
  for (const auto& [scene, at_least] : floor) {
    eval::SceneScore s, e;
    ASSERT_TRUE(
        eval::ScoreScene(dir + "/" + scene + ".pcd", eval::MosdOptions(seg::Method::kOrganized), &s)
            .ok())
        << scene;
    ASSERT_TRUE(
        eval::ScoreScene(dir + "/" + scene + ".pcd", eval::MosdOptions(seg::Method::kEuclidean), &e)
            .ok())
        << scene;
    ASSERT_FALSE(s.parts.empty()) << scene << ": no labelled part scored";
    EXPECT_GE(s.Count(eval::PartResult::kFound), at_least) << scene;
    found += s.Count(eval::PartResult::kFound);
    euclidean_found += e.Count(eval::PartResult::kFound);
    parts += static_cast<int>(s.parts.size());
    extra += s.extra;
  }
  std::printf("organized: %d / %d parts found, %d extra clusters; euclidean: %d found\n", found,
              parts, extra, euclidean_found);
  EXPECT_EQ(parts, 51);
  EXPECT_LE(extra, 2);
  EXPECT_GT(found, euclidean_found + 10);  // what the method is for: touching and stacked objects
}

// PCL's supervoxels + LCCP (lccp_baseline.h), the baseline the organized method is scored beside,
// on the same development scenes: it runs through PCL itself, and the figures are a floor (when
// this was written: 44 of 51 found and 9 extra clusters in the release build, 42 and 10 in CI's
// ASan + UBSan build, Debug at -O1). The organized method finds at least as many with fewer
// extra clusters; were that to change, results.md's comparison would be wrong.
TEST(Mosd, PclLccpIsScoredBesideTheOrganizedSegmentation) {
  DEIXIS_REQUIRE_DATA(dir, "mosd_tabletop");
  int found = 0, parts = 0, extra = 0, organized_found = 0, organized_extra = 0;
  const eval::LccpOptions lccp;
  for (const std::string& path : eval::ListScenes(dir)) {
    eval::SceneScore s, o;
    ASSERT_TRUE(
        eval::ScoreScene(path, eval::MosdOptions(seg::Method::kEuclidean), &s, {}, &lccp).ok())
        << path;
    ASSERT_TRUE(eval::ScoreScene(path, eval::MosdOptions(seg::Method::kOrganized), &o).ok())
        << path;
    EXPECT_GT(s.clusters, 0) << path;
    found += s.Count(eval::PartResult::kFound);
    parts += static_cast<int>(s.parts.size());
    extra += s.extra;
    organized_found += o.Count(eval::PartResult::kFound);
    organized_extra += o.extra;
  }
  std::printf("lccp: %d / %d parts found, %d extra clusters; organized: %d found, %d extra\n",
              found, parts, extra, organized_found, organized_extra);
  EXPECT_EQ(parts, 51);
  EXPECT_GE(found, 42);
  EXPECT_LE(extra, 12);
  EXPECT_GE(organized_found, found);
  EXPECT_LT(organized_extra, extra);
}

// The scoring itself: one cluster per part is found; two parts in one cluster are both
// under-segmented; a part split in two is over-segmented; a cluster of table is extra.
TEST(MosdScoring, CountsFoundMergedSplitAndExtraAsDefined) {
  std::vector<uint32_t> labels(3000, 1);
  for (int i = 0; i < 1000; ++i) labels[i] = 20;
  for (int i = 1000; i < 2000; ++i) labels[i] = 30;
  auto range = [](int a, int b) {
    std::vector<int> v;
    for (int i = a; i < b; ++i) v.push_back(i);
    return v;
  };
  auto found = eval::ScoreClusters(labels, {range(0, 1000), range(1000, 2000)});
  EXPECT_EQ(found.Count(eval::PartResult::kFound), 2);
  EXPECT_EQ(found.extra, 0);
  auto merged = eval::ScoreClusters(labels, {range(0, 2000)});
  EXPECT_EQ(merged.Count(eval::PartResult::kUnder), 2);
  auto split = eval::ScoreClusters(
      labels, {range(0, 500), range(500, 1000), range(1000, 2000), range(2000, 2600)});
  EXPECT_EQ(split.Count(eval::PartResult::kOver), 1);
  EXPECT_EQ(split.Count(eval::PartResult::kFound), 1);
  EXPECT_EQ(split.extra, 2);  // the second half of part 20, and the table piece
  auto none = eval::ScoreClusters(labels, {});
  EXPECT_EQ(none.Count(eval::PartResult::kLost), 2);
}

// The held-out choice of the organized method's checked parameters: a scene never helps choose
// the configuration it is scored with. Scene 2 alone prefers configuration 2; without it the
// others' best (0) is chosen; on a tie of parts found the fewer extra clusters decide, then the
// nearer to the defaults.
TEST(MosdHeldOut, AChoiceNeverSeesTheSceneItScores) {
  const std::vector<std::pair<size_t, size_t>> configs = {{0, 0}, {1, 0}, {2, 0}};
  const std::pair<size_t, size_t> defaults{1, 0};
  // found[c][s], extra[c][s]
  const std::vector<std::vector<int>> found = {{3, 3, 0}, {2, 2, 1}, {1, 1, 9}};
  const std::vector<std::vector<int>> extra = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(eval::ChooseHeldOut(found, extra, configs, defaults, {true, true, true}), 2u);
  EXPECT_EQ(eval::ChooseHeldOut(found, extra, configs, defaults, {true, true, false}), 0u);
  const std::vector<std::vector<int>> tied = {{2, 2, 2}, {2, 2, 2}, {2, 2, 2}};
  EXPECT_EQ(eval::ChooseHeldOut(tied, {{1, 0, 0}, {1, 0, 0}, {0, 0, 0}}, configs, defaults,
                                {true, true, true}),
            2u)
      << "fewer extra clusters";
  EXPECT_EQ(eval::ChooseHeldOut(tied, extra, configs, defaults, {true, true, true}), 1u)
      << "the defaults on a full tie";
}

// On the development scenes, each scored with the crease angle and smallest region chosen
// without its own category (a kind of scene never seen): no part fewer than with the defaults
// (47 of 51 when this was written, 2026-12-20; deixis segment-score --held-out). A smaller grid
// than the command's, to keep the test quick.
TEST(MosdHeldOut, TheDevelopmentScenesScoreAsWellWithParametersChosenWithoutTheirCategory) {
  DEIXIS_REQUIRE_DATA(dir, "mosd_tabletop");
  eval::HeldOutGrid grid;
  grid.concave_deg = {20, 25, 30};
  grid.min_region_cm2 = {3, 4, 5};
  eval::HeldOutResult r;
  const auto scenes = eval::ListScenes(dir);
  ASSERT_EQ(scenes.size(), 15u);
  ASSERT_TRUE(
      eval::HeldOutOrganized(scenes, eval::ReadCategories(dir + "/PROVENANCE.md"), grid, &r).ok());
  int found = 0, parts = 0, extra = 0;
  std::set<std::string> categories;
  for (size_t s = 0; s < scenes.size(); ++s) {
    const eval::SceneScore& sc = r.table[r.without_category[s]][s];
    categories.insert(sc.category);
    found += sc.Count(eval::PartResult::kFound);
    parts += static_cast<int>(sc.parts.size());
    extra += sc.extra;
  }
  EXPECT_EQ(categories.size(), 4u) << "the four learn categories, each left out in turn";
  EXPECT_EQ(parts, 51);
  EXPECT_GE(found, 47);
  EXPECT_LE(extra, 2);
}

TEST(CloudIo, ABrokenFileIsAClearError) {
  auto p = std::filesystem::temp_directory_path() / "broken.pcd";
  std::ofstream(p) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
                      "10\nHEIGHT 1\nPOINTS 10\nDATA ascii\n1 2 3\n";
  ingest::Cloud c;
  Status st = ingest::LoadPcd(p.string(), &c);
  EXPECT_FALSE(st.ok());
  ingest::DepthImage img;
  EXPECT_FALSE(ingest::LoadDepthTiff(p.string(), &img).ok());
}

}  // namespace
}  // namespace deixis
