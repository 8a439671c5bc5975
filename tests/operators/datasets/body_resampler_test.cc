// A tracker's stream onto 30 Hz by its own times: as the dataset readers resample theirs.
#include "operators/datasets/body_resampler.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "operators/body/joint_layouts.h"
#include "operators/datasets/kinect_v1_readers.h"

namespace deixis::ingest {
namespace {

constexpr int64_t kPeriod = 33'333'333;

BodySample At(float x) {
  BodySample s;
  s.skeleton.tracked = true;
  for (int j = 0; j < kinect::kJointCount; ++j) {
    s.skeleton.joint[j] = {x + j, 1.0f, 2.0f};
    s.skeleton.tracking[j] = kinect::Tracking::kTracked;
  }
  s.face = {true, x, 0, 0};
  return s;
}

TEST(BodyResampler, A30HzTrackerWithJitterPassesUnchanged) {
  BodyResampler r(30.0, 1'000'000'000);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int64_t> jitter(-2'000'000, 2'000'000);  // +-2 ms
  std::vector<BodySample> out;
  for (int i = 0; i < 100; ++i) {
    const int64_t t = 7'000'000'000 + i * kPeriod + (i ? jitter(rng) : 0);
    ASSERT_EQ(r.Add(t, At(float(i)), &out), BodyResampler::Fed::kOk);
    ASSERT_EQ(out.size(), size_t(i + 1)) << "one frame out for each in, at once";
    EXPECT_EQ(out.back().skeleton.joint[0].x(), float(i));
  }
}

TEST(BodyResampler, A15HzTrackerGetsTheFramesBetweenInterpolated) {
  BodyResampler r(30.0, 1'000'000'000);
  std::vector<BodySample> out;
  for (int i = 0; i < 10; ++i)
    ASSERT_EQ(r.Add(i * 2 * kPeriod, At(float(2 * i)), &out), BodyResampler::Fed::kOk);
  ASSERT_EQ(out.size(), 19u);
  for (int k = 0; k < 19; ++k) {
    EXPECT_NEAR(out[k].skeleton.joint[3].x(), k + 3.0f, 1e-5) << k;
    EXPECT_NEAR(out[k].face.pitch, float(k), 1e-5) << k;
  }
}

TEST(BodyResampler, AJointMissingOnEitherSideIsMissingBetweenAndStatesTakeTheLower) {
  BodyResampler r(30.0, 1'000'000'000);
  BodySample a = At(0), b = At(2);
  a.skeleton.tracking[5] = kinect::Tracking::kNotTracked;
  b.skeleton.tracking[6] = kinect::Tracking::kInferred;
  b.face.tracked = false;
  std::vector<BodySample> out;
  r.Add(0, a, &out);
  r.Add(2 * kPeriod, b, &out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].skeleton.tracking[5], kinect::Tracking::kNotTracked);
  EXPECT_FALSE(out[1].skeleton.joint[5].allFinite());
  EXPECT_EQ(out[1].skeleton.tracking[6], kinect::Tracking::kInferred);
  EXPECT_EQ(out[1].skeleton.tracking[7], kinect::Tracking::kTracked);
  EXPECT_FALSE(out[1].face.tracked);  // halfway: the later frame's (no face)
}

TEST(BodyResampler, RepeatsBackwardsAndPausesAreTold) {
  BodyResampler r(30.0, 500'000'000);
  std::vector<BodySample> out;
  EXPECT_EQ(r.Add(1'000'000'000, At(0), &out), BodyResampler::Fed::kOk);
  EXPECT_EQ(r.Add(1'000'000'000, At(1), &out), BodyResampler::Fed::kRepeated);
  EXPECT_EQ(r.Add(900'000'000, At(1), &out), BodyResampler::Fed::kBackwards);
  EXPECT_EQ(out.size(), 1u);
  // A second's pause (over the 0.5 s limit): the grid starts again at the frame after it.
  EXPECT_EQ(r.Add(2'000'000'000, At(5), &out), BodyResampler::Fed::kRestarted);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].skeleton.joint[0].x(), 5.0f);
}

// UTKinect rows fed live (each mapped by the bridge's Kinect v1 layout, at frame number / 30 s)
// give bit for bit the frames its reader gives from the file.
TEST(BodyResampler, UtKinectRowsFedLiveGiveTheReadersFrames) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "deixis_resampler_joints_s01_e01.txt").string();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 3.0f);
  const int numbers[] = {10, 12, 15, 15, 16, 19, 25, 27, 27, 30};
  std::vector<std::vector<float>> rows;
  {
    std::ofstream f(path);
    for (int n : numbers) {
      rows.emplace_back();
      f << n;
      for (int k = 0; k < 60; ++k) {
        rows.back().push_back(u(rng));
        char buf[32];
        std::snprintf(buf, sizeof buf, "  %.6f", rows.back().back());
        f << buf;
        rows.back().back() = std::strtof(buf, nullptr);
      }
      f << "\n";
    }
  }
  Recording rec;
  int first = 0;
  ASSERT_TRUE(ReadUtKinectJoints(path, &rec, &first).ok());
  std::filesystem::remove(path);
  BodyResampler r(30.0, 1'000'000'000);
  std::vector<BodySample> out;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i + 1 < rows.size() && numbers[i + 1] == numbers[i]) continue;  // its last row
    std::vector<kinect::TrackerJoint> j(20);
    for (int k = 0; k < 20; ++k)
      j[k] = {rows[i][3 * k], rows[i][3 * k + 1], rows[i][3 * k + 2], 1.0f};
    BodySample s;
    ASSERT_TRUE(kinect::SkeletonFromLayout(kinect::Layout::kKinectV1, kinect::Axes::kKinect, 1.0f,
                                           j.data(), 20, &s.skeleton)
                    .ok());
    r.Add(static_cast<int64_t>(numbers[i] * 1e9 / 30.0 + 0.5), s, &out);
  }
  ASSERT_EQ(out.size(), rec.frames.size());
  for (size_t k = 0; k < out.size(); ++k)
    for (int j = 0; j < kinect::kJointCount; ++j) {
      ASSERT_EQ(out[k].skeleton.tracking[j], rec.frames[k].skeleton.tracking[j]) << k << " " << j;
      if (out[k].skeleton.tracking[j] == kinect::Tracking::kNotTracked) continue;
      EXPECT_EQ(out[k].skeleton.joint[j], rec.frames[k].skeleton.joint[j]) << k << " " << j;
    }
}

}  // namespace
}  // namespace deixis::ingest
