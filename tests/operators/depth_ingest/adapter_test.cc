// depth_ingest through its contract alone: the simulated scenario as a sensor stream.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/operators/adapter_util.h"

namespace deixis::adapters {
namespace {

TEST(DepthIngestAdapter, TheSimulatedSensorGivesBodiesAt30HzAndDepthAtItsRate) {
  std::unique_ptr<OperatorRunner> r;
  const Status st = OperatorRunner::Create(
      "type: depth_ingest\nparams: {source: sim, depth_rate_hz: 5, scenario: " + SourceDir() +
          "/profiles/scenarios/default.yaml}",
      &r);
  ASSERT_TRUE(st.ok()) << st.message();
  ASSERT_TRUE(r->Run(2'000'000'000).ok());
  const auto& body = r->Outputs("body");
  ASSERT_GE(body.size(), 59u);
  ASSERT_LE(body.size(), 61u);
  for (size_t i = 1; i < body.size(); ++i)
    EXPECT_NEAR(body[i].t_ns - body[i - 1].t_ns, 33'333'333, 1) << i;
  const auto* b = body[10].message->As<msg::BodyFrame>();
  EXPECT_EQ(b->joints()->size(), static_cast<size_t>(kinect::kJointCount));
  const auto& depth = r->Outputs("depth");
  ASSERT_GE(depth.size(), 9u);
  ASSERT_LE(depth.size(), 11u);
  const auto* d = depth[0].message->As<msg::DepthFrame>();
  EXPECT_EQ(d->width(), 512);
  EXPECT_EQ(d->height(), 424);
  EXPECT_EQ(d->depth_mm()->size(), 512u * 424u);
  EXPECT_FALSE(r->Outputs("truth").empty());  // the scene, at least
}

TEST(DepthIngestAdapter, ASimulatedSourceWithoutAScenarioFailsAtOpen) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: depth_ingest\nparams: {source: sim}", &r).ok());
  const Status st = r->Run(1'000'000'000);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("scenario"), std::string::npos) << st.message();
}

// A tracker's BodyFrame as the bridge publishes it: its own time in sensor_time_ns.
MessagePtr TrackerBody(const ingest::BodySample& s, uint32_t frame, int64_t sensor_ns) {
  flatbuffers::FlatBufferBuilder fbb;
  auto hdr = msg::CreateHeader(fbb, frame, sensor_ns, sensor_ns);
  return Finish(
      fbb, kinect::BodyFrameToMessage(fbb, hdr, frame, s.body_id, s.skeleton, s.face, sensor_ns));
}

std::string HealthText(const OperatorRunner& r) {
  std::string all;
  for (const auto& e : r.HealthEvents())
    if (const auto* h = e.message->As<msg::HealthEvent>(); h && h->what())
      all += h->what()->str() + "\n";
  return all;
}

TEST(DepthIngestAdapter, AnExternal15HzTrackerBecomesA30HzStreamByItsOwnTimes) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: depth_ingest\nparams: {source: external}", &r).ok());
  sim::Person person;
  person.body_losses_per_min = 0;
  sim::BodySim body(person, {}, 1);
  std::vector<ingest::BodySample> fed;
  // The tracker's clock starts at 5 s; its frames reach deixis 2 ms after they were taken.
  for (int i = 0; i < 30; ++i) {
    const int64_t sensor = 5'000'000'000 + static_cast<int64_t>(i) * 1'000'000'000 / 15;
    ASSERT_TRUE(r->Feed("tracker_body", sensor - 5'000'000'000 + 2'000'000,
                        TrackerBody(fed.emplace_back(body.At(i / 15.0)), i, sensor))
                    .ok());
  }
  ASSERT_TRUE(r->Run(2'100'000'000).ok());
  const auto& out = r->Outputs("body");
  ASSERT_EQ(out.size(), 59u);  // 30 frames at 15 Hz span 29/15 s: 59 frames at 30 Hz
  for (size_t i = 0; i < out.size(); ++i) {
    const auto* b = out[i].message->As<msg::BodyFrame>();
    EXPECT_EQ(b->frame_index(), i);
    // Even frames are the tracker's, odd ones halfway between two of them.
    const auto& a = fed[i / 2].skeleton.joint[kinect::kHandRight];
    const Eigen::Vector3f want =
        i % 2 == 0
            ? a
            : Eigen::Vector3f(a + 0.5f * (fed[i / 2 + 1].skeleton.joint[kinect::kHandRight] - a));
    const msg::Joint* hand = b->joints()->Get(kinect::kHandRight);
    EXPECT_NEAR(hand->x(), want.x(), 1e-5) << i;
    EXPECT_NEAR(hand->y(), want.y(), 1e-5) << i;
  }
  // An odd frame is given with the even one after it: the stream lags by one tracker frame.
  EXPECT_EQ(out[1].t_ns, out[2].t_ns);
  EXPECT_EQ(HealthText(*r).find("sensor lost"), std::string::npos) << HealthText(*r);
}

TEST(DepthIngestAdapter, ASilentTrackerIsASensorLostAndItsReturnIsSaid) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create(
                  "type: depth_ingest\nparams: {source: external, lost_after_ms: 500}", &r)
                  .ok());
  sim::BodySim body(sim::Person{}, {}, 1);
  // Frames for 1 s, nothing for 2 s, then frames again.
  for (int i = 0; i < 90; ++i) {
    if (i >= 30 && i < 60) continue;
    const int64_t t = static_cast<int64_t>(i) * 1'000'000'000 / 30;
    ASSERT_TRUE(r->Feed("tracker_body", t, TrackerBody(body.At(i / 30.0), i, t)).ok());
  }
  ASSERT_TRUE(r->Run(3'200'000'000).ok());
  const std::string h = HealthText(*r);
  EXPECT_NE(h.find("sensor lost: no tracker frame for"), std::string::npos) << h;
  EXPECT_NE(h.find("sensor back"), std::string::npos) << h;
  // The pause was longer than max_gap_ms (1 s): not interpolated over, the grid starts again.
  EXPECT_EQ(r->Outputs("body").size(), 60u);
}

TEST(DepthIngestAdapter, ATrackerThatGoesBackInTimeOrSendsABrokenImageIsToldAndDropped) {
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create("type: depth_ingest\nparams: {source: external}", &r).ok());
  sim::BodySim body(sim::Person{}, {}, 1);
  ASSERT_TRUE(r->Feed("tracker_body", 0, TrackerBody(body.At(0), 0, 1'000'000'000)).ok());
  ASSERT_TRUE(r->Feed("tracker_body", 33'000'000, TrackerBody(body.At(0), 1, 900'000'000)).ok());
  flatbuffers::FlatBufferBuilder fbb;
  std::vector<uint16_t> px(10 * 10, 1000);
  auto data = fbb.CreateVector(px);
  auto hdr = msg::CreateHeader(fbb, 0, 0, 0);
  const msg::Intrinsics k(0.0f, 0.0f, 5.0f, 5.0f);  // no focal length
  ASSERT_TRUE(r->Feed("tracker_depth", 40'000'000,
                      Finish(fbb, msg::CreateDepthFrame(fbb, hdr, 0, 10, 10, &k, data)))
                  .ok());
  flatbuffers::FlatBufferBuilder ok;
  auto data2 = ok.CreateVector(px);
  auto hdr2 = msg::CreateHeader(ok, 1, 0, 0);
  const msg::Intrinsics k2(365.0f, 365.0f, 5.0f, 5.0f);
  ASSERT_TRUE(r->Feed("tracker_depth", 50'000'000,
                      Finish(ok, msg::CreateDepthFrame(ok, hdr2, 1, 10, 10, &k2, data2)))
                  .ok());
  ASSERT_TRUE(r->Run(200'000'000).ok());
  const std::string h = HealthText(*r);
  EXPECT_NE(h.find("goes back in time"), std::string::npos) << h;
  EXPECT_NE(h.find("no usable intrinsics"), std::string::npos) << h;
  EXPECT_EQ(r->Outputs("body").size(), 1u);
  ASSERT_EQ(r->Outputs("depth").size(), 1u);
  EXPECT_EQ(r->Outputs("depth")[0].message->As<msg::DepthFrame>()->depth_mm()->size(), 100u);
}

TEST(DepthIngestAdapter, AMicrophoneWithoutASoundServerIsAClearErrorAtOpen) {
  ::setenv("PULSE_SERVER", "unix:/nonexistent/deixis-test.sock", 1);
  std::unique_ptr<OperatorRunner> r;
  ASSERT_TRUE(OperatorRunner::Create(
                  "type: depth_ingest\nparams: {source: external, microphone: default}", &r)
                  .ok());
  const Status st = r->Run(100'000'000);
  ::unsetenv("PULSE_SERVER");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("microphone"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace deixis::adapters
