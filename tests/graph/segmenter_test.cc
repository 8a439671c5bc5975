// cluster_segmenter in a graph, on rendered depth frames: calibration, the three-point fallback of
// a tilted sensor, the objects near a pointed location, and bad frames.
#include <gtest/gtest.h>

#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

std::string Graph(const std::string& scene_params, const std::string& segmenter_params,
                  double x = 0, double z = 3) {
  return fmt::format(R"(
operators:
  scene: {{type: test_depth_scene, params: {{{}}}, outputs: {{depth: depth}}}}
  pointer: {{type: test_target, params: {{x: {}, z: {}, at_ms: 50}}, outputs: {{target: target}}}}
  segmenter:
    type: cluster_segmenter
    params: {{{}}}
    inputs: {{depth: depth, target: target}}
    outputs: {{floor: floor, objects: objects}}
)",
                     scene_params, x, z, segmenter_params);
}

struct Seen {
  std::vector<std::tuple<float, float, msg::FloorSource>> floors;  // n.y, d, source
  std::vector<int> objects;
  std::vector<std::string> health;
};

Seen RunGraph(const std::string& yaml) {
  TestRun run(LoadText(yaml));
  Seen s;
  EXPECT_TRUE(run.exec
                  ->Tap("floor",
                        [&](const graph::MessagePtr& m) {
                          auto* f = m->As<msg::FloorPlane>();
                          s.floors.emplace_back(f->b(), f->d(), f->source());
                        })
                  .ok());
  EXPECT_TRUE(run.exec
                  ->Tap("objects",
                        [&](const graph::MessagePtr& m) {
                          s.objects.push_back(static_cast<int>(
                              m->As<msg::ObjectCandidates>()->candidates()->size()));
                        })
                  .ok());
  EXPECT_TRUE(run.exec
                  ->Tap("health.events",
                        [&](const graph::MessagePtr& m) {
                          s.health.push_back(m->As<msg::HealthEvent>()->what()->str());
                        })
                  .ok());
  run.Run();
  return s;
}

// The floor is calibrated on the first frame by RANSAC; the target finds the three objects.
TEST(Segmenter, CalibratesTheFloorAndFindsTheThreeObjects) {
  Seen s = RunGraph(Graph("count: 3", ""));
  ASSERT_GE(s.floors.size(), 1u);
  EXPECT_NEAR(std::get<0>(s.floors[0]), 1.0f, 1e-3);
  EXPECT_NEAR(std::get<1>(s.floors[0]), 0.7f, 0.01);
  EXPECT_EQ(std::get<2>(s.floors[0]), msg::FloorSource::Ransac);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0], 3);
  EXPECT_TRUE(s.health.empty());
}

// A sensor pitched down by 30° (the floor fills the view, 30° off its y axis): no floor near it;
// the profile's three points are used and the failure is said.
TEST(Segmenter, ATiltedSensorFallsBackToTheThreeFloorPoints) {
  Seen s =
      RunGraph(Graph("count: 2, tilt_deg: -30", "floor_points: '0,-0.7,2; 1,-0.7,3; -1,-0.7,4'"));
  ASSERT_EQ(s.floors.size(), 1u);
  EXPECT_EQ(std::get<2>(s.floors[0]), msg::FloorSource::ThreePoints);
  EXPECT_NEAR(std::get<1>(s.floors[0]), 0.7f, 1e-5);
  ASSERT_FALSE(s.health.empty());
  EXPECT_NE(s.health[0].find("floor calibration failed"), std::string::npos) << s.health[0];
}

TEST(Segmenter, WithoutFloorPointsATiltedSensorIsAnErrorEvent) {
  Seen s = RunGraph(Graph("count: 1, tilt_deg: -30", ""));
  EXPECT_TRUE(s.floors.empty());
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0], 0);  // no floor: no candidates, but an answer
  ASSERT_FALSE(s.health.empty());
  EXPECT_NE(s.health[0].find("no floor_points"), std::string::npos);
}

TEST(Segmenter, NothingNearAnEmptySpot) {
  Seen s = RunGraph(Graph("count: 3", "", -1.5, 2.5));
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0], 0);
}

// A frame whose pixel count does not match its size is refused with a health event; the graph
// goes on (and, with no good frame, has no floor).
TEST(Segmenter, AMalformedDepthFrameIsRefusedAndReported) {
  Seen s = RunGraph(Graph("count: 2, corrupt: true", ""));
  EXPECT_TRUE(s.floors.empty());
  ASSERT_GE(s.health.size(), 2u);
  EXPECT_NE(s.health[0].find("512x424 with 108544 values"), std::string::npos) << s.health[0];
}

}  // namespace
}  // namespace deixis::testing
