// Recognition logic: the metrics of paper 3.1, the labels' known defects, the static pointing
// detector, the head-swing detector, the DTW bank's merging, the parameter file, and LOSOCV on
// the real HuPBA recordings.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "deploy/evaluation/metrics.h"
#include "deploy/evaluation/recognition_eval.h"
#include "operators/datasets/datasets.h"
#include "operators/gestures/gesture_bank.h"
#include "operators/gestures/gesture_params.h"
#include "operators/gestures/head_swings.h"
#include "operators/gestures/point_detector.h"
#include "tests/operators/data_dir.h"

namespace deixis {
namespace {

using eval::Span;

std::string Temp(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "deixis-recognition-test";
  std::filesystem::create_directories(dir);
  auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// ---- metrics ----

TEST(Metrics, OverlapIsIntersectionOverUnionOfFrames) {
  EXPECT_DOUBLE_EQ(eval::Overlap({0, 9}, {5, 14}), 5.0 / 15.0);
  EXPECT_DOUBLE_EQ(eval::Overlap({0, 9}, {0, 9}), 1.0);
  EXPECT_DOUBLE_EQ(eval::Overlap({0, 9}, {10, 19}), 0.0);
}

// A detection shifted by three frames is perfect once 7 do-not-care frames hide the boundaries.
TEST(Metrics, JaccardIgnoresDoNotCareFramesAroundLabelledBoundaries) {
  const std::vector<Span> truth{{20, 39}};
  const std::vector<Span> shifted{{23, 42}};
  // dnc 1 leaves out frames 20 and 39: T = 21..38, D = 23..42 without 39.
  EXPECT_NEAR(eval::JaccardDnc(truth, shifted, 100, 1), 16.0 / 21.0, 1e-12);
  EXPECT_DOUBLE_EQ(eval::JaccardDnc(truth, shifted, 100, 7), 1.0);
  EXPECT_DOUBLE_EQ(eval::JaccardDnc(truth, {}, 100, 7), 0.0);
  EXPECT_TRUE(std::isnan(eval::JaccardDnc({}, {}, 100, 7)));
}

// Each labelled instance is matched once; the extra detection is a false positive.
TEST(Metrics, F1MatchesOneToOneAtTheOverlapThreshold) {
  const std::vector<Span> truth{{10, 29}, {60, 79}};
  const std::vector<Span> det{{12, 30}, {14, 28}, {100, 110}};
  eval::Counts c = eval::MatchByOverlap(truth, det, 0.4);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 2);
  EXPECT_EQ(c.fn, 1);
  EXPECT_DOUBLE_EQ(c.F1(), 2.0 / 5.0);
  // At an overlap threshold above what the best detection reaches, nothing matches.
  EXPECT_EQ(eval::MatchByOverlap(truth, {{25, 40}}, 0.4).tp, 0);
}

// ---- labels ----

TEST(Labels, AHeaderWithoutUserIdIsReadByPosition) {
  std::string path = Temp(
      "gt_a.csv", "sep=, \nGestureType, FirstFrame, LastFrame\n5, 0, 75, 125\n5, -1, 130, 140\n");
  std::string subject;
  std::vector<ingest::Interval> labels;
  std::vector<std::string> warnings;
  ASSERT_TRUE(ingest::ReadHr2iGroundTruth(path, &subject, &labels, &warnings).ok());
  EXPECT_EQ(subject, "5");
  ASSERT_EQ(labels.size(), 1u);  // the "other" segment is not kept
  EXPECT_EQ(labels[0].gesture, ingest::Gesture::kWave);
  EXPECT_EQ(labels[0].begin, 74);  // 1-based in the file
  EXPECT_EQ(labels[0].end, 124);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("read by position"), std::string::npos);
}

TEST(Labels, AnInvertedIntervalIsRejectedWithAWarningAndLeftUnscored) {
  std::string path =
      Temp("gt_b.csv",
           "sep=, \nUserId, GestureType, FirstFrame, LastFrame\n5, 3, 468, 211\n5, 1, 250, 319\n");
  std::string subject;
  std::vector<ingest::Interval> labels;
  std::vector<std::string> warnings;
  std::array<bool, ingest::kGestureCount> unscored{};
  ASSERT_TRUE(ingest::ReadHr2iGroundTruth(path, &subject, &labels, &warnings, &unscored).ok());
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].gesture, ingest::Gesture::kNod);
  EXPECT_TRUE(unscored[3]);
  EXPECT_FALSE(unscored[1]);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find(path + ":3: point_at interval 468-211 starts after it ends"),
            std::string::npos)
      << warnings[0];
}

TEST(Labels, AMalformedRowNamesFileAndLine) {
  std::string path =
      Temp("gt_c.csv", "sep=, \nUserId, GestureType, FirstFrame, LastFrame\n5, 3, x, 211\n");
  std::string subject;
  std::vector<ingest::Interval> labels;
  Status st = ingest::ReadHr2iGroundTruth(path, &subject, &labels, nullptr);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind(path + ":3:", 0), 0u) << st.message();
}

// ---- static pointing (eq. 8) ----

gestures::FrameInput Pointing(int64_t i, bool pose, float hand_x = 0.4f) {
  gestures::FrameInput f;
  f.index = i;
  f.right.valid = true;
  f.right.hip_hand = pose ? 0.5f : 0.1f;
  f.right.elbow_angle = pose ? 3.0f : 1.5f;
  f.right.hand = {hand_x, 0.8f, 2.0f};
  f.right.elbow = {hand_x - 0.25f, 0.9f, 2.0f};  // the forearm aims down a little
  f.left.valid = true;                           // left arm resting
  f.left.hip_hand = 0.1f;
  f.left.elbow_angle = 3.0f;
  return f;
}

TEST(PointDetector, RecognisesAHoldAfterFpFramesAndReportsItsWholeExtent) {
  gestures::PointParams p;
  p.frames = 10;
  gestures::PointDetector d(p);
  std::vector<gestures::PointDetector::Event> ev;
  for (int i = 0; i < 5; ++i) d.Push(Pointing(i, false), &ev);
  for (int i = 5; i < 40; ++i) d.Push(Pointing(i, true), &ev);
  for (int i = 40; i < 45; ++i) d.Push(Pointing(i, false), &ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].type, gestures::PointDetector::Event::Type::kRecognized);
  EXPECT_EQ(ev[0].arm, gestures::Side::kRight);
  EXPECT_EQ(ev[0].begin, 5);
  EXPECT_EQ(ev[0].end, 14);  // after F_p = 10 frames
  EXPECT_EQ(ev[1].type, gestures::PointDetector::Event::Type::kEnded);
  EXPECT_EQ(ev[1].end, 39);
}

// An arm held up (a straight-arm wave's top, a stretch) is straight and far from the hip, and may
// be still for F_p frames: not a point at the floor.
TEST(PointDetector, AnArmRaisedAboveTheHorizontalIsNotPointing) {
  gestures::PointParams p;
  p.frames = 10;
  for (float rise_deg : {30.0f, 60.0f, 90.0f}) {
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 40; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      const float r = rise_deg * static_cast<float>(M_PI) / 180;
      f.right.elbow = f.right.hand - 0.25f * Eigen::Vector3f(std::cos(r), std::sin(r), 0);
      d.Push(f, &ev);
    }
    EXPECT_TRUE(ev.empty()) << rise_deg << "°";
  }
}

TEST(PointDetector, AMovingHandIsNotPointing) {
  gestures::PointParams p;
  p.frames = 10;
  p.max_hand_step_m = 0.02f;
  gestures::PointDetector d(p);
  std::vector<gestures::PointDetector::Event> ev;
  for (int i = 0; i < 40; ++i) d.Push(Pointing(i, true, 0.05f * i), &ev);  // 5 cm per frame
  EXPECT_TRUE(ev.empty());
}

TEST(PointDetector, ToleratesTwoLostFramesButNotThree) {
  gestures::PointParams p;
  p.frames = 10;
  for (int lost : {2, 3}) {
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 8; ++i) d.Push(Pointing(i, true), &ev);
    for (int i = 8; i < 8 + lost; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      f.right.valid = false;
      d.Push(f, &ev);
    }
    for (int i = 8 + lost; i < 12 + lost; ++i) d.Push(Pointing(i, true), &ev);
    if (lost == 2) {
      ASSERT_EQ(ev.size(), 1u) << "lost " << lost;
      EXPECT_EQ(ev[0].begin, 0);
    } else {
      EXPECT_TRUE(ev.empty()) << "lost " << lost;  // the hold restarted after the gap
    }
  }
}

// An arm lowered slowly (1.5 cm a frame) passes the step test for many frames: with the hold
// radius it is no point, and a real hold that follows it begins where the hand came to rest.
TEST(PointDetector, WithAHoldRadiusASlowlyMovingArmIsNotPointing) {
  gestures::PointParams p;
  p.frames = 10;
  auto run = [&](float radius) {
    p.hold_radius_m = radius;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 20; ++i) d.Push(Pointing(i, true, 0.4f + 0.015f * i), &ev);
    for (int i = 20; i < 40; ++i) d.Push(Pointing(i, true, 0.4f + 0.015f * 20), &ev);
    d.Flush(40, &ev);
    return ev;
  };
  const auto step = run(0);
  ASSERT_FALSE(step.empty());
  EXPECT_EQ(step[0].begin, 0);  // the step test takes the moving arm for a point
  const auto held = run(0.05f);
  ASSERT_EQ(held.size(), 2u);
  EXPECT_GE(held[0].begin, 15);  // the hold starts when the hand is (nearly) at rest
  EXPECT_LE(held[0].begin, 20);
  EXPECT_EQ(held[1].end, 39);
}

// A flicker of the pose (an elbow angle under T_ea for three frames) inside a recognised hold:
// one point with gap_frames, two without.
TEST(PointDetector, AGapKeepsOnePointOneAndTwoWithout) {
  gestures::PointParams p;
  p.frames = 10;
  for (int gap : {0, 5}) {
    p.gap_frames = gap;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 60; ++i) d.Push(Pointing(i, i < 20 || i >= 23), &ev);
    d.Flush(60, &ev);
    int ended = 0;
    for (const auto& e : ev) ended += e.type == gestures::PointDetector::Event::Type::kEnded;
    EXPECT_EQ(ended, gap ? 1 : 2) << "gap " << gap;
    if (gap) {
      EXPECT_EQ(ev.back().begin, 0);
      EXPECT_EQ(ev.back().end, 59);
    }
  }
}

// A steep point near the feet: the hand 0.3 m from the hip (under T_d = 0.35), the arm 35° out
// from the trunk. Recognised with min_elevation_deg 30, not by eq. 8 alone; a hanging arm (10°
// out) is not, either way.
TEST(PointDetector, AnArmRaisedFromTheSideMayStandInForTheHandToHipDistance) {
  gestures::PointParams p;
  p.frames = 10;
  p.min_hand_hip_m = 0.35f;
  auto run = [&](float elevation_deg, float arm_out_deg) {
    p.min_elevation_deg = elevation_deg;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    const float a = arm_out_deg * static_cast<float>(M_PI) / 180;
    for (int i = 0; i < 30; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      f.body_valid = true;
      f.up = {0, 1, 0};
      f.right.hip_hand = 0.3f;
      f.right.shoulder = {0.2f, 1.4f, 2.0f};
      f.right.hand = f.right.shoulder + 0.6f * Eigen::Vector3f(0, -std::cos(a), -std::sin(a));
      f.right.elbow = f.right.shoulder + 0.3f * Eigen::Vector3f(0, -std::cos(a), -std::sin(a));
      d.Push(f, &ev);
    }
    return ev.size();
  };
  EXPECT_EQ(run(0, 35), 0u);
  EXPECT_EQ(run(30, 35), 1u);
  EXPECT_EQ(run(30, 10), 0u);
}

// Both arms held out alike (stretching, "stop", HuPBA's other gestures) point at no one place.
TEST(PointDetector, OneArmOnlyTakesNoPointWhileBothArmsAreHeldOut) {
  gestures::PointParams p;
  p.frames = 10;
  for (bool one_arm : {false, true}) {
    p.one_arm = one_arm;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 30; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      f.left = f.right;
      f.left.hand.x() = -f.right.hand.x();
      f.left.elbow.x() = -f.right.elbow.x();
      d.Push(f, &ev);
    }
    for (int i = 30; i < 60; ++i) d.Push(Pointing(i, true), &ev);  // then the right arm alone
    d.Flush(60, &ev);
    ASSERT_FALSE(ev.empty());
    if (one_arm) {
      for (const auto& e : ev) EXPECT_EQ(e.arm, gestures::Side::kRight);
      EXPECT_EQ(ev[0].end, 30);  // recognised on the first frame the left arm is down
    } else {
      EXPECT_EQ(ev[0].end, 9);
    }
  }
}

// The arm busy (carrying, reaching: bent, away from the hip) or at rest by the side.
gestures::ArmInput Busy(const gestures::ArmInput& a) {
  gestures::ArmInput b = a;
  b.hip_hand = 0.35f;
  b.elbow_angle = 1.5f;
  return b;
}

// A hold made on purpose sets out from the side; one that arrives from a busy arm (carrying,
// picking up, a throw's follow-through) does not, unless the rest was recent enough.
TEST(PointDetector, FromRestTakesOnlyAHoldThatSetOutFromTheSide) {
  gestures::PointParams p;
  p.frames = 10;
  auto recognised = [&](int from_rest, int rest_frames, int busy_frames) {
    p.from_rest_frames = from_rest;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    int i = 0;
    for (; i < rest_frames; ++i) d.Push(Pointing(i, false), &ev);  // hanging: 0.1 m from the hip
    for (int k = 0; k < busy_frames; ++k, ++i) {
      gestures::FrameInput f = Pointing(i, false);
      f.right = Busy(f.right);
      d.Push(f, &ev);
    }
    for (int k = 0; k < 30; ++k, ++i) d.Push(Pointing(i, true), &ev);
    d.Flush(i, &ev);
    return !ev.empty();
  };
  EXPECT_TRUE(recognised(0, 0, 40));    // off: eq. 8 takes it
  EXPECT_FALSE(recognised(30, 0, 40));  // never at rest
  EXPECT_TRUE(recognised(30, 10, 0));   // straight up from the side
  EXPECT_TRUE(recognised(30, 10, 25));  // rested 26 frames before the hold
  EXPECT_FALSE(recognised(30, 10, 40));
  EXPECT_TRUE(recognised(60, 10, 40));
}

// While the other hand is busy (both hands on a box, pushing, sitting down) a hold is no point;
// it is recognised when the other hand comes down, and an untracked other arm holds nothing up.
TEST(PointDetector, OtherRestWaitsForTheOtherHandToHang) {
  gestures::PointParams p;
  p.frames = 10;
  p.other_rest_m = 0.25f;
  std::vector<gestures::PointDetector::Event> ev;
  {
    gestures::PointDetector d(p);
    for (int i = 0; i < 60; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      if (i < 30) f.left = Busy(f.left);
      d.Push(f, &ev);
    }
  }
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].type, gestures::PointDetector::Event::Type::kRecognized);
  EXPECT_EQ(ev[0].begin, 0);
  EXPECT_EQ(ev[0].end, 30);  // the first frame the left hand hangs
  ev.clear();
  {
    gestures::PointDetector d(p);
    for (int i = 0; i < 30; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      f.left.valid = false;
      d.Push(f, &ev);
    }
  }
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].end, 9);
  ev.clear();
  {
    gestures::PointDetector d(p);
    for (int i = 0; i < 30; ++i) {
      gestures::FrameInput f = Pointing(i, true);
      f.left.hip_hand = std::nanf("");  // a broken distance is no rest
      d.Push(f, &ev);
    }
  }
  EXPECT_TRUE(ev.empty());
}

// People stand still to point: someone who walks (carrying, on the way to sit down) with an arm
// held out in eq. 8's pose is recognised only once the shoulders have stayed within still_m over
// the last still_frames frames.
TEST(PointDetector, StillWaitsForTheBodyToStandStill) {
  gestures::PointParams p;
  p.frames = 10;
  p.max_hand_step_m = 0.04f;
  auto first_recognised = [&](float still_m, bool left_tracked, bool nan_shoulder) {
    p.still_m = still_m;
    p.still_frames = 30;
    gestures::PointDetector d(p);
    std::vector<gestures::PointDetector::Event> ev;
    for (int i = 0; i < 160; ++i) {
      // Walking towards the sensor at 1 cm a frame (0.3 m/s) until frame 89, then standing; the
      // arm hangs until frame 30, then is held out in the pose.
      gestures::FrameInput f = Pointing(i, i >= 30);
      const Eigen::Vector3f at(0, 0, -0.01f * static_cast<float>(std::min(i, 89)));
      f.right.hand += at;
      f.right.elbow += at;
      f.right.shoulder = Eigen::Vector3f(0.2f, 1.4f, 2.0f) + at;
      f.left.shoulder = Eigen::Vector3f(-0.2f, 1.4f, 2.0f) + at;
      f.left.valid = left_tracked;
      if (nan_shoulder && i % 7 == 0) f.left.shoulder.x() = std::nanf("");
      d.Push(f, &ev);
    }
    d.Flush(160, &ev);
    for (const auto& e : ev)
      if (e.type == gestures::PointDetector::Event::Type::kRecognized) return e.end;
    return int64_t{-1};
  };
  EXPECT_EQ(first_recognised(0, true, false), 39);  // off: eq. 8 takes it while walking
  // Within 0.105 m over the last 30 frames (79-108) from frame 108, 19 frames after the last step
  // (at 107 frame 78 is 0.11 m away).
  EXPECT_EQ(first_recognised(0.105f, true, false), 108);
  EXPECT_EQ(first_recognised(0.5f, true, false), 39);  // 0.29 m in 30 frames is within 0.5 m
  // A frame with a broken shoulder gives no sample and changes nothing else.
  EXPECT_EQ(first_recognised(0.105f, true, true), 108);
  // Without both shoulders the body's motion is unknown: nothing is seen against the point.
  EXPECT_EQ(first_recognised(0.1f, false, false), 39);
}

// A restarted sensor side counts from 0 again; the person may stand elsewhere. The detector
// takes a frame index before the last as a new stream: the old hold is ended, the body's
// history forgotten, and a hold of the new stream is recognised after F_p frames of its own.
// Before, the shoulders of the old stream, a metre away, kept the body "moving" until the new
// indices caught up with the old ones.
TEST(PointDetector, AFrameIndexThatGoesBackIsANewStream) {
  gestures::PointParams p;
  p.frames = 10;
  p.still_m = 0.1f;
  p.still_frames = 60;
  gestures::PointDetector d(p);
  std::vector<gestures::PointDetector::Event> ev;
  auto at = [](int64_t i, float x) {
    gestures::FrameInput f = Pointing(i, true);
    f.right.shoulder = {0.2f + x, 1.4f, 2.0f};
    f.left.shoulder = {-0.2f + x, 1.4f, 2.0f};
    f.right.hand.x() += x;
    f.right.elbow.x() += x;
    return f;
  };
  for (int64_t i = 5000; i < 5030; ++i) d.Push(at(i, 0), &ev);
  d.Push(at(5029, 0), &ev);  // the last frame again: a duplicate, nothing new
  ASSERT_EQ(ev.size(), 1u);  // recognised in the old stream
  ev.clear();
  for (int64_t i = 0; i < 30; ++i) d.Push(at(i, 1.0f), &ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].type, gestures::PointDetector::Event::Type::kEnded);
  EXPECT_EQ(ev[0].end, 5029);
  EXPECT_EQ(ev[1].type, gestures::PointDetector::Event::Type::kRecognized);
  EXPECT_EQ(ev[1].begin, 0);
  EXPECT_EQ(ev[1].end, 9);
}

// ---- head swings ----

std::vector<gestures::HeadSwings::Event> Swing(float amp_value, float amp_other, int period,
                                               int frames, const gestures::SwingParams& p) {
  gestures::HeadSwings h(p);
  std::vector<gestures::HeadSwings::Event> ev;
  for (int i = 0; i < 30; ++i) h.Push(i, true, 0, 0, &ev);  // still
  for (int i = 30; i < 30 + frames; ++i) {
    const float ph = 2.0f * static_cast<float>(M_PI) * (i - 30) / period;
    h.Push(i, true, amp_value * std::sin(ph), amp_other * std::sin(ph + 1.0f), &ev);
  }
  for (int i = 30 + frames; i < 120 + frames; ++i) h.Push(i, true, 0, 0, &ev);
  h.Flush(&ev);
  return ev;
}

TEST(HeadSwings, RecognisesAnOscillationAndItsExtent) {
  gestures::SwingParams p{6.0f, 2, 20, 1.5f};
  auto ev = Swing(10, 1, 24, 48, p);  // two periods of ±10°
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].type, gestures::HeadSwings::Event::Type::kRecognized);
  EXPECT_EQ(ev[1].type, gestures::HeadSwings::Event::Type::kEnded);
  EXPECT_GE(ev[1].begin, 28);
  EXPECT_LE(ev[1].end, 80);
}

// The first turning point is where the head set off, not the highest noise peak of the stillness
// before it: the face yaw rests at -4 +- 1 degrees, peaks at -1.2 27 frames before the shake sets
// off at frame 60 (HuPBA user 3), then swings +-40 degrees. The shake begins at 59, not at the
// peak (33). Timed from the peak, its first swing was 31 frames long, over the 30-frame limit, and
// the shake was reported from its second turning point (64).
TEST(HeadSwings, AShakeBeginsWhereTheHeadSetsOffNotAtANoisePeakBefore) {
  gestures::SwingParams p{24.0f, 2, 30, 3.0f};
  gestures::HeadSwings h(p);
  std::vector<gestures::HeadSwings::Event> ev;
  int i = 0;
  for (; i < 60; ++i) h.Push(i, true, i == 33 ? -1.2f : -4.0f + ((i % 3) - 1), 0, &ev);
  for (int k = 1; k <= 5; ++k, ++i) h.Push(i, true, -4 - 36 * k / 5.0f, 0, &ev);  // to -40
  for (int half = 0; half < 4; ++half)
    for (int k = 1; k <= 10; ++k, ++i)  // -40 -> +40 -> -40 ...
      h.Push(i, true, (half % 2 == 0 ? 1 : -1) * (-40 + 80 * k / 10.0f), 0, &ev);
  for (int k = 0; k < 80; ++k, ++i) h.Push(i, true, -4, 0, &ev);
  h.Flush(&ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[1].type, gestures::HeadSwings::Event::Type::kEnded);
  EXPECT_EQ(ev[1].begin, 59);
  EXPECT_EQ(ev[1].end, 104);  // the last turning point
}

TEST(HeadSwings, IgnoresSmallSwingsAndSwingsOfTheOtherAxis) {
  gestures::SwingParams p{6.0f, 2, 20, 1.5f};
  EXPECT_TRUE(Swing(2, 0, 24, 48, p).empty());    // below the amplitude
  EXPECT_TRUE(Swing(10, 12, 24, 48, p).empty());  // the other axis moves as much: not dominant
}

// The other axis is judged swing by swing, not over the whole run: two nods (pitch ±10°, yaw
// still) followed at once by a shake whose yaw swings ±25° while the face tracker's pitch also
// swings ±10° (HuPBA: a shake moves the tracked pitch by 15-20°). The nods are one gesture that
// ends where the shake begins; judged over the whole run, the shake's yaw would have made the
// pitch not dominant and the nods would have been lost (or, recognised early, absorbed the shake).
// A shake whose turning points are only known well after them: the face swings ±40° in 20
// frames from turn to turn, lingering near each extreme for 12 frames (HuPBA user 2: 39-40° for
// ten frames before turning back), so each turn is confirmed ~15 frames after it, 35 frames after
// the turn before, with a 30-frame limit on a swing. The swings themselves are 20 frames: a shake.
// (It was ended swing after swing: the limit was measured to the frame that confirmed the turn.)
TEST(HeadSwings, ATurnKnownLateStillContinuesTheShake) {
  gestures::SwingParams p{30.0f, 2, 30, 1.5f};
  gestures::HeadSwings h(p);
  std::vector<gestures::HeadSwings::Event> ev;
  int i = 0;
  for (; i < 20; ++i) h.Push(i, true, -40, 0, &ev);
  for (int half = 0; half < 5; ++half) {
    const float s = half % 2 == 0 ? 1.0f : -1.0f;  // towards +40, then -40, ...
    for (int k = 1; k <= 8; ++k, ++i)
      h.Push(i, true, s * (-40 + 80 * k / 8.0f), 0, &ev);  // the swing
    for (int k = 1; k <= 12; ++k, ++i)
      h.Push(i, true, s * (40 - 4 * k / 12.0f), 0, &ev);  // lingering
  }
  for (int k = 0; k < 60; ++k, ++i) h.Push(i, true, 0, 0, &ev);
  h.Flush(&ev);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev[0].type, gestures::HeadSwings::Event::Type::kRecognized);
  int recognised = 0;
  for (const auto& e : ev) recognised += e.type == gestures::HeadSwings::Event::Type::kRecognized;
  EXPECT_EQ(recognised, 1);  // one shake, not pieces of it
}

// The face tracker's pitch jumps for single frames during a shake (HuPBA user 4: 30-70°): each
// jump made the swing around it not dominant and cut the shake into pieces too short to count.
// With median 3 a jump of one frame is gone; a real tilt of several frames is not.
TEST(HeadSwings, AOneFrameJumpOfTheOtherAxisIsNotAMovementWithMedian3) {
  auto shakes = [](int median, int glitch_frames) {
    gestures::SwingParams p{20.0f, 2, 30, 2.0f, median};
    gestures::HeadSwings h(p);
    std::vector<gestures::HeadSwings::Event> ev;
    for (int i = 0; i < 200; ++i) {
      const float yaw = i >= 20 && i < 140
                            ? 35.0f * static_cast<float>(std::sin(2 * M_PI * (i - 20) / 24))
                            : 0.0f;
      float pitch = 0;
      if (i >= 20 && i < 140 && (i - 20) % 12 == 0 && glitch_frames > 0)
        pitch = 60;  // in every swing
      if (glitch_frames > 1 && i >= 20 && i < 140 && (i - 20) % 12 < glitch_frames) pitch = 60;
      h.Push(i, true, yaw, pitch, &ev);
    }
    h.Flush(&ev);
    int recognised = 0;
    for (const auto& e : ev) recognised += e.type == gestures::HeadSwings::Event::Type::kRecognized;
    return recognised;
  };
  EXPECT_EQ(shakes(1, 0), 1) << "the shake";
  EXPECT_EQ(shakes(1, 1), 0)
      << "without the median, a one-frame jump in every swing: no swing counts";
  EXPECT_EQ(shakes(3, 1), 1) << "with it the shake is one";
  EXPECT_EQ(shakes(3, 3), 0) << "a tilt of three frames is still a movement of the other axis";
}

TEST(HeadSwings, EachSwingMustBeDominantSoANodNextToAShakeEndsThere) {
  gestures::SwingParams p{6.0f, 2, 20, 2.0f};
  gestures::HeadSwings h(p);
  std::vector<gestures::HeadSwings::Event> ev;
  int i = 0;
  for (; i < 30; ++i) h.Push(i, true, 0, 0, &ev);
  for (; i < 30 + 48; ++i) h.Push(i, true, 10 * std::sin(2 * M_PI * (i - 30) / 24), 0, &ev);
  for (; i < 30 + 48 + 72; ++i) {
    const double ph = 2 * M_PI * (i - 78) / 24;
    h.Push(i, true, 10 * std::sin(ph), 25 * std::sin(ph + 0.5), &ev);
  }
  for (; i < 250; ++i) h.Push(i, true, 0, 0, &ev);
  h.Flush(&ev);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].type, gestures::HeadSwings::Event::Type::kRecognized);
  EXPECT_EQ(ev[1].type, gestures::HeadSwings::Event::Type::kEnded);
  EXPECT_LE(ev[1].end, 84);  // the last nod's turning point, not inside the shake
}

// nod.signal face: the face pitch swings and the face is lost at each lowest point for 8 frames;
// the losses are skipped over and the nod is recognised. With signal head and no head joint, none.
TEST(DtwBank, ANodFromTheFacePitchOverTheLossesAtItsLowestPoints) {
  auto run = [](const std::string& signal) {
    gestures::GestureParams p;
    p.face.method = "swings";
    p.nod.swings = {10.0f, 2, 40, 1.5f};
    p.nod.signal = signal;
    gestures::DtwBank bank(p, 1u << 1);
    std::vector<gestures::Detection> out;
    for (int i = 0; i < 200; ++i) {
      gestures::FrameInput f;
      f.index = i;
      const float pitch =
          i < 30 ? 0.0f : 20.0f * static_cast<float>(std::sin(2 * M_PI * (i - 30) / 30));
      f.face.tracked = pitch < 15.0f;  // lost when bowed furthest
      f.face.pitch = f.face.tracked ? pitch : 0.0f;
      f.face.yaw = 0;
      bank.Push(f, &out);
    }
    bank.Flush(&out);
    return out;
  };
  const auto face = run("face");
  ASSERT_FALSE(face.empty());
  EXPECT_EQ(face[0].kind, gestures::Kind::kNod);
  EXPECT_FALSE(face[0].continuation);
  EXPECT_TRUE(run("head").empty());
  EXPECT_FALSE(run("either").empty());
}

// ---- the bank ----

gestures::GestureParams BankParams() {
  gestures::GestureParams p;
  p.wave.model = {{0.3f, 1.0f, 0}, {0.6f, 2.0f, 0}, {0.3f, 1.0f, 0}};
  p.wave.mu = 0.5f;
  p.wave.alpha = 0.5f;
  p.nod.model = p.negate.model = {{1, 0, 0}, {-1, 0, 0}};
  p.merge_gap_frames = 10;
  return p;
}

// Three oscillations in a row are one wave: announced once (when eq. 5 first holds), everything
// after it (the final alignments, the next oscillations) continues it.
// A sensor side that restarts counts its frames from 0 again. The bank takes a frame index that
// goes back as a new stream: the wave under way when the old stream stopped is ended, and a
// wave in the new stream is recognised where it is, as by a new bank. Before, the wave
// recogniser took the new frames for the old stream's past and recognised nothing.
TEST(DtwBank, AFrameIndexThatGoesBackIsANewStream) {
  gestures::GestureParams p;
  p.wave.method = "swings";
  p.face.method = "swings";
  gestures::DtwBank bank(p, 1u);
  std::vector<gestures::Detection> out;
  auto frame = [](int64_t index, bool waving, int phase) {
    gestures::FrameInput f;
    f.index = index;
    f.right.valid = true;
    f.right.shoulder = {0.2f, 1.4f, 2.5f};
    const float x = waving ? 0.15f * std::sin(2.0f * static_cast<float>(M_PI) * phase / 30) : 0;
    f.right.hand = f.right.shoulder +
                   (waving ? Eigen::Vector3f(x, 0.25f, -0.1f) : Eigen::Vector3f(0.05f, -0.6f, 0));
    f.right.elbow = f.right.shoulder + Eigen::Vector3f(0.05f, waving ? 0 : -0.3f, 0);
    f.body_valid = true;
    return f;
  };
  for (int i = 0; i < 400; ++i) bank.Push(frame(1000 + i, i >= 300, i), &out);  // waving at the end
  ASSERT_FALSE(out.empty());
  EXPECT_GE(out[0].begin, 1290);
  out.clear();
  for (int i = 0; i < 300; ++i) bank.Push(frame(i, i >= 100 && i < 200, i), &out);
  bank.Flush(&out);
  int found = 0;
  for (const auto& d : out) {
    if (d.continuation || d.kind != gestures::Kind::kWave) continue;
    EXPECT_GE(d.begin, 90);
    EXPECT_LE(d.end, 210);
    ++found;
  }
  EXPECT_EQ(found, 1) << "the new stream's wave, once";
}

TEST(DtwBank, ConsecutiveMatchesOfAWaveAreContinuations) {
  gestures::DtwBank bank(BankParams(), 1u);
  std::vector<gestures::Detection> out;
  int64_t i = 0;
  auto push = [&](float d, float t) {
    gestures::FrameInput f;
    f.index = i++;
    f.right = {true, d, t, 0};
    bank.Push(f, &out);
  };
  for (int k = 0; k < 5; ++k) push(0.1f, 3.0f);
  for (int rep = 0; rep < 3; ++rep) {
    push(0.3f, 1.0f);
    push(0.6f, 2.0f);
    push(0.3f, 1.0f);
  }
  for (int k = 0; k < 30; ++k) push(0.1f, 3.0f);
  bank.Flush(&out);
  ASSERT_GE(out.size(), 3u);
  EXPECT_FALSE(out[0].continuation);
  for (size_t k = 1; k < out.size(); ++k) EXPECT_TRUE(out[k].continuation) << k;
  EXPECT_EQ(out[0].arm, gestures::Side::kRight);
  EXPECT_EQ(out[0].begin, 5);
  EXPECT_EQ(out[0].reported_at, out[0].end);  // announced at the frame it was recognised
  EXPECT_EQ(out.back().end, 13);              // the last oscillation's end
}

// ---- the parameter file ----

TEST(GestureParams, RoundTripsThroughItsFile) {
  gestures::GestureParams p = BankParams();
  p.face.method = "swings";
  p.nod.swings = {7, 3, 33, 2.5f};
  p.nod.signal = "either";
  p.point.frames = 17;
  p.point.still_m = 0.15f;
  p.point.still_frames = 45;
  const std::string path = Temp("params.yaml", "");
  ASSERT_TRUE(gestures::WriteGestureParams(path, p).ok());
  gestures::GestureParams q;
  Status st = gestures::ReadGestureParams(path, &q);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(q.face.method, "swings");
  EXPECT_EQ(q.nod.swings.min_swings, 3);
  EXPECT_EQ(q.nod.swings.max_swing_frames, 33);
  EXPECT_EQ(q.nod.signal, "either");
  EXPECT_EQ(q.point.frames, 17);
  EXPECT_FLOAT_EQ(q.point.still_m, 0.15f);
  EXPECT_EQ(q.point.still_frames, 45);
  ASSERT_EQ(q.wave.model.size(), 3u);
  EXPECT_FLOAT_EQ(q.wave.model[1][1], 2.0f);
}

TEST(GestureParams, ABrokenFileIsAClearError) {
  gestures::GestureParams q;
  Status st = gestures::ReadGestureParams(
      Temp("bad.yaml", "wave: {mu: 3, alpha: 0.5, model: [[1, 2, 3]]}\n"), &q);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("a model frame has 2 values"), std::string::npos) << st.message();
}

// The text of a parameter file written from BankParams(), for tests that break one value in it.
std::string WrittenParamsText(const std::string& name) {
  const std::string path = Temp(name, "");
  EXPECT_TRUE(gestures::WriteGestureParams(path, BankParams()).ok());
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(GestureParams, AnUnknownNodSignalIsAClearError) {
  std::string text = WrittenParamsText("signal.yaml");
  const size_t at = text.find("signal: head");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 12, "signal: chin");
  gestures::GestureParams q;
  Status st = gestures::ReadGestureParams(Temp("signal.yaml", text), &q);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("nod.signal 'chin': use head, face or either"), std::string::npos)
      << st.message();
}

// NaN thresholds (and a median filter that does not exist) were taken as they were.
TEST(GestureParams, NaNThresholdsAreClearErrors) {
  const std::string text = WrittenParamsText("nan.yaml");
  const std::pair<std::string, std::string> edits[] = {
      {"min_hand_hip_m: ", "must be finite"},
      {"amplitude_deg: ", "swings: amplitude_deg in (0, 360)"},
      {"dominance: ", "dominance > 0 and finite"},
      {"median: ", "median"},
      {"still_m: ", "still_m in [0, 2]"}};
  for (const auto& [key, want] : edits) {
    std::string t = text;
    const size_t at =
        t.find(key, key == "dominance: " ? t.find("negate:") : 0);  // the shake's, not the wave's
    ASSERT_NE(at, std::string::npos) << key;
    const size_t end = t.find_first_of(",}\n", at);
    t.replace(at + key.size(), end - at - key.size(), key == "median: " ? "2" : ".nan");
    gestures::GestureParams q;
    const Status st = gestures::ReadGestureParams(Temp("nan.yaml", t), &q);
    EXPECT_FALSE(st.ok()) << key;
    EXPECT_NE(st.message().find(want), std::string::npos) << key << ": " << st.message();
  }
}

// ---- on the real recordings ----

// The shipped parameters build their models from the authors' reference recordings.
TEST(GestureParams, TheShippedParametersLoadWithTheirModels) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");
  gestures::GestureParams p;
  Status st = gestures::ReadGestureParams(
      std::string(DEIXIS_SOURCE_DIR) + "/profiles/gestures/hupba.yaml", &p);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(p.wave.model.size(), 36u);
  EXPECT_FALSE(p.nod.model.empty());
}

// The HuPBA development sequences, prepared, and the authors' reference models.
void PrepareHupba(const std::string& dir, const std::string& extras,
                  std::vector<eval::PreparedSequence>* seqs, eval::ModelSources* models) {
  ingest::Dataset ds;
  ASSERT_TRUE(ingest::LoadDataset(dir, &ds).ok());
  for (const auto& s : ds.sequences) seqs->push_back(eval::Prepare(s));
  ASSERT_TRUE(eval::LoadModelSources(extras, models).ok());
}

// Leave-one-subject-out over the HuPBA users, as in paper 3.1.1: the figures must not fall below
// what this implementation reaches (2026-12-20: wave 1.00 with the hand swings, 0.94 with the DTW;
// nod 1.00, negate 0.91, point 0.97 with the head swings and the centre of a tie; negate 0.78 and
// nod 0.95 with the Jaccard breaking ties), less a small margin; the paper had 0.84, 0.60, 0.61,
// 0.82.
TEST(Losocv, HupbaScoresStayAtTheirMeasuredLevel) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  std::vector<eval::PreparedSequence> seqs;
  eval::ModelSources models;
  ASSERT_NO_FATAL_FAILURE(PrepareHupba(dir, extras, &seqs, &models));
  eval::TrainOptions opt;
  opt.face_method = "swings";
  opt.wave_method = "swings";  // as hupba.yaml is trained
  opt.select = "nested";       // as `deixis train`: with "best" the 6-range pointing grid overfits
  eval::TrainResult res;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &res).ok());
  ASSERT_EQ(res.folds.size(), 4u);
  const double floor[4] = {0.90, 0.90, 0.85, 0.90};
  for (int g = 0; g < 4; ++g) {
    const auto f1 = eval::MeanStd(res.losocv.gestures[g].f1_at_04);
    EXPECT_GE(f1.mean, floor[g]) << ingest::GestureName(static_cast<ingest::Gesture>(g));
  }
  // Each fold bounds its waves as HuPBA labels them, the swinging alone (motion_bounds; 2026-12-20:
  // wave Jaccard 0.82 against 0.72 from the raise to the lowering).
  EXPECT_GE(eval::MeanStd(res.losocv.gestures[0].jaccard_at_7).mean, 0.78);
  for (const auto& f : res.folds) EXPECT_EQ(f.params.wave.swings.motion_bounds, 1) << f.left_out;
  // Deterministic: the same data gives the same choices and scores (the tables are filled and the
  // folds chosen on all cores). On a grid of at most two values a range: the property does not
  // depend on the grid's size, and the whole grid twice was most of this test's 500 s under
  // AddressSanitizer in CI.
  eval::TrainOptions small = opt;
  eval::Grid& g = small.grid;
  auto two = [](auto& v) {
    if (v.size() > 2) v.resize(2);
  };
  for (auto* v : {&g.mu_wave,
                  &g.alpha,
                  &g.mu_face,
                  &g.threshold_deg,
                  &g.min_hand_hip_m,
                  &g.min_elbow_rad,
                  &g.point_elevation_deg,
                  &g.point_hold_radius_m,
                  &g.swing_amplitude_deg,
                  &g.swing_dominance,
                  &g.wave_amplitude_m,
                  &g.wave_min_height_m,
                  &g.wave_dominance,
                  &g.wave_arc_min_height_m,
                  &g.wave_forward_dominance,
                  &g.wave_arc_dominance,
                  &g.wave_sweep_min_height_m,
                  &g.wave_sweep_dominance,
                  &g.wave_retrace,
                  &g.wave_continue_factor})
    two(*v);
  for (auto* v :
       {&g.every_f, &g.point_frames, &g.point_gap_frames, &g.point_one_arm, &g.swing_min,
        &g.swing_max_frames, &g.swing_median, &g.nod_swing_median, &g.wave_min_swings,
        &g.wave_max_swing_frames, &g.wave_odd_swings, &g.wave_lowered_ends, &g.wave_motion_bounds})
    two(*v);
  ASSERT_LT(eval::GridSize(g), eval::GridSize(opt.grid) / 20);
  eval::TrainResult once, again;
  ASSERT_TRUE(eval::Train(seqs, models, small, &once).ok());
  ASSERT_TRUE(eval::Train(seqs, models, small, &again).ok());
  EXPECT_EQ(again.params.wave.swings.amplitude_m, once.params.wave.swings.amplitude_m);
  EXPECT_EQ(again.params.wave.swings.motion_bounds, once.params.wave.swings.motion_bounds);
  EXPECT_EQ(again.params.nod.swings.amplitude_deg, once.params.nod.swings.amplitude_deg);
  EXPECT_EQ(again.params.negate.swings.max_swing_frames,
            once.params.negate.swings.max_swing_frames);
  EXPECT_EQ(again.params.point.min_hand_hip_m, once.params.point.min_hand_hip_m);
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(again.losocv.gestures[k].f1_at_04, once.losocv.gestures[k].f1_at_04);
}

// An unknown way of choosing a fold's configuration, or of breaking its ties, is an error that
// names the known ones.
TEST(Losocv, AnUnknownWayOfChoosingIsAnError) {
  const struct {
    std::string eval::TrainOptions::*option;
    const char *value, *want;
  } cases[] = {{&eval::TrainOptions::select, "median", "use best, plateau or nested"},
               {&eval::TrainOptions::tie, "random", "use centre or jaccard"}};
  for (const auto& c : cases) {
    eval::TrainOptions opt;
    opt.*c.option = c.value;
    eval::TrainResult r;
    const Status st = eval::Train({}, {}, opt, &r);
    ASSERT_FALSE(st.ok()) << c.value;
    EXPECT_NE(st.message().find(c.want), std::string::npos) << st.message();
  }
}

// A grid override names a range and gives values it can take; the wave's switches are 0 or 1.
TEST(Losocv, AGridOverrideIsCheckedBeforeTraining) {
  eval::Grid g = eval::PaperGrid();
  EXPECT_TRUE(eval::OverrideGrid("wave_motion_bounds=0:1:1", &g).ok());
  EXPECT_EQ(g.wave_motion_bounds, (std::vector<int>{0, 1}));
  EXPECT_TRUE(eval::OverrideGrid("wave_lowered_ends=1", &g).ok());
  EXPECT_EQ(g.wave_lowered_ends, (std::vector<int>{1}));
  for (const char* bad :
       {"wave_motion_bounds=0:2:1", "wave_lowered_ends=3", "no_such_range=1", "wave_amplitude_m"}) {
    const Status st = eval::OverrideGrid(bad, &g);
    EXPECT_FALSE(st.ok()) << bad;
    EXPECT_NE(st.message().find(bad), std::string::npos) << st.message();
  }
  EXPECT_EQ(g.wave_motion_bounds, (std::vector<int>{0, 1})) << "a refused override changes nothing";
}

// A tie of the best F1 goes to the configuration in the middle of the tied region, not to its edge
// where the tightest detections give the best Jaccard (the fold without HuPBA user 2 chose the
// shortest of the equally good shake limits, 25 of 25-45 frames, and lost user 2's slow shakes).
TEST(Losocv, ATieGoesToTheMiddleOfTheTiedRegion) {
  // One range of seven values; 1-5 tie, 1 has the best Jaccard.
  const std::vector<double> decide{0.5, 1, 1, 1, 1, 1, 0.7}, js{0, 0.9, 0.8, 0.7, 0.6, 0.5, 0};
  EXPECT_EQ(eval::BreakTie(decide, decide, js, {7}, "jaccard"), 1u);
  EXPECT_EQ(eval::BreakTie(decide, decide, js, {7}, "centre"), 3u);
  // Without a grid that matches, or with a single best, the margin decides nothing.
  EXPECT_EQ(eval::BreakTie(decide, decide, js, {}, "centre"), 1u);
  EXPECT_EQ(eval::BreakTie({0.2, 0.9, 0.3}, {0.2, 0.9, 0.3}, {1, 0, 1}, {3}, "centre"), 1u);
  // Two ranges, 3 x 4 (the second varies fastest): the tie is rows 0-2 of columns 1-3 but for
  // (0, 3); the middle, one step inside both ways along both ranges, is (1, 2) = 6.
  std::vector<double> d2(12, 0.1);
  for (int r = 0; r < 3; ++r)
    for (int c = 1; c < 4; ++c) d2[r * 4 + c] = 1;
  d2[3] = 0.1;
  std::vector<double> j2(12, 0);
  j2[1] = 1;  // the corner has the best Jaccard
  EXPECT_EQ(eval::BreakTie(d2, d2, j2, {3, 4}, "jaccard"), 1u);
  EXPECT_EQ(eval::BreakTie(d2, d2, j2, {3, 4}, "centre"), 6u);
}

// The nod's amplitude: the smallest value that ties goes first, then the middle along the other
// ranges. Amplitudes 0-3 (first range) x 5 values of another: amplitude 0 ties at one value of the
// other range only, amplitude 2 over all five. The centre takes (2, 2); amplitude first (0, 4).
TEST(Losocv, TheNodsAmplitudeTakesTheSmallestThatTies) {
  std::vector<double> d(20, 0.5), js(20, 0);
  d[0 * 5 + 4] = 1;
  for (int o = 0; o < 5; ++o) d[2 * 5 + o] = 1;
  EXPECT_EQ(eval::BreakTie(d, d, js, {4, 5}, "centre"), 12u);
  EXPECT_EQ(eval::BreakTie(d, d, js, {4, 5}, "centre", 0), 4u);
  // The first range is the other one: within amplitude 2, the lowest of the other range.
  EXPECT_EQ(eval::BreakTie(d, d, js, {4, 5}, "centre", 1), 10u);
  // Ties broken as before within the smallest amplitude: the middle of its run.
  for (int o = 1; o < 4; ++o) d[0 * 5 + o] = 1;
  EXPECT_EQ(eval::BreakTie(d, d, js, {4, 5}, "centre", 0), 2u);
}

class LosocvFolds : public ::testing::TestWithParam<const char*> {};

// Leave-one-subject-out must not let a subject's data choose the parameters it is scored with:
// each fold's choice is exactly what training on the other subjects alone chooses. Not vacuous: at
// least one fold's choice differs from the choice on every subject (so a fold that peeked at the
// left-out subject would be seen). For each way of choosing (nested: its inner folds too must
// leave the fold's subject out).
TEST_P(LosocvFolds, AFoldNeverSeesTheSubjectItScores) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  std::vector<eval::PreparedSequence> seqs;
  eval::ModelSources models;
  ASSERT_NO_FATAL_FAILURE(PrepareHupba(dir, extras, &seqs, &models));
  eval::TrainOptions opt;
  opt.face_method = "swings";
  opt.wave_method = "swings";
  opt.select = GetParam();
  // A small grid, so that the test is quick; its ranges still let the folds disagree.
  for (const char* g :
       {"mu_face=7", "F=4", "D=10", "mu_wave=3", "alpha=0.5", "T_ea=2.3", "F_p=15",
        "swing_dominance=1.5:3:1.5", "swing_max_frames=35:55:10", "wave_max_swing_frames=45",
        "wave_dominance=1", "wave_forward_dominance=0.5", "wave_arc_min_height_m=0.3"})
    ASSERT_TRUE(eval::OverrideGrid(g, &opt.grid).ok()) << g;
  eval::TrainResult all;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &all).ok());
  ASSERT_EQ(all.folds.size(), 4u);
  auto key = [](const gestures::GestureParams& p) {
    return std::tuple(p.nod.swings.amplitude_deg, p.nod.swings.max_swing_frames,
                      p.nod.swings.dominance, p.negate.swings.amplitude_deg,
                      p.negate.swings.max_swing_frames, p.wave.swings.amplitude_m,
                      p.wave.swings.min_height_m, p.point.min_hand_hip_m, p.point.from_rest_frames,
                      p.point.other_rest_m, p.point.still_m);
  };
  int differs = 0;
  eval::TrainOptions alone = opt;
  alone.cross_validate = false;
  for (const auto& fold : all.folds) {
    std::vector<eval::PreparedSequence> others;
    for (const auto& s : seqs)
      if (s.subject != fold.left_out) others.push_back(s);
    ASSERT_LT(others.size(), seqs.size()) << fold.left_out;
    eval::TrainResult without;
    ASSERT_TRUE(eval::Train(others, models, alone, &without).ok());
    EXPECT_EQ(key(fold.params), key(without.params)) << "fold without " << fold.left_out;
    differs += key(fold.params) != key(all.params);
  }
  EXPECT_GT(differs, 0)
      << "every fold chose what all subjects choose: the check above compared nothing";
}
INSTANTIATE_TEST_SUITE_P(Select, LosocvFolds, ::testing::Values("best", "nested"));

// A sequence of 180 frames: the right arm in `before` for 60, pointing for 60, in `before` again.
eval::PreparedSequence PointSequence(const std::string& dataset, const std::string& subject,
                                     bool busy_before, bool labelled) {
  eval::PreparedSequence s;
  s.dataset = dataset;
  s.subject = dataset + "/" + subject;
  s.name = subject;
  s.frames = 180;
  for (int i = 0; i < s.frames; ++i) {
    const bool pose = i >= 60 && i < 120;
    gestures::FrameInput f = Pointing(i, pose);
    if (!pose && busy_before) f.right = Busy(f.right);
    s.left.push_back(f.left);
    s.right.push_back(f.right);
  }
  s.face.resize(s.frames);
  s.head.assign(s.frames, {0, 0, 0});
  s.body.resize(s.frames);
  s.unscored = {false, true, true, !labelled};
  if (labelled)
    s.truth[3] = {{60, 119}};
  else
    s.other_activity = {{0, 179}};  // ingest: the labelled actions that are not waves
  return s;
}

// A point in the other activity of a dataset that labels no pointing (UTKinect's carrying, MSR
// Action3D's hammering) is a false positive when the cues of a point on purpose are chosen: here
// they refuse it at no cost and are taken; with no such activity to train on they stay off.
TEST(Losocv, FalsePointsInOtherActivityChooseTheCuesOfAPointOnPurpose) {
  std::vector<eval::PreparedSequence> seqs = {
      PointSequence("lab", "1", false, true), PointSequence("lab", "2", false, true),
      PointSequence("other", "1", true, false), PointSequence("other", "2", true, false)};
  eval::TrainOptions opt;
  opt.face_method = "swings";
  opt.wave_method = "swings";
  for (const char* g :
       {"T_d=0.3", "T_ea=2.4", "F_p=15", "point_elevation_deg=0", "point_hold_radius_m=0",
        "point_gap_frames=0", "point_one_arm=0", "point_from_rest_frames=0:90:90",
        "point_other_rest_m=0", "swing_amplitude_deg=10", "swing_max_frames=30",
        "swing_dominance=1", "wave_amplitude_m=0.2", "wave_max_swing_frames=45"})
    ASSERT_TRUE(eval::OverrideGrid(g, &opt.grid).ok()) << g;
  eval::ModelSources models;
  eval::TrainResult with_other;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &with_other).ok());
  EXPECT_EQ(with_other.params.point.from_rest_frames, 90);
  // Each fold chose without its subject, and still had the other dataset's second subject.
  ASSERT_EQ(with_other.folds.size(), 4u);
  for (const auto& f : with_other.folds)
    EXPECT_EQ(f.params.point.from_rest_frames, 90) << f.left_out;
  const auto by = eval::ByDataset(with_other.losocv);
  ASSERT_EQ(by.size(), 3u);  // lab, other, all
  EXPECT_EQ(by[1].dataset, "other");
  EXPECT_EQ(by[1].false_alarms[3], 0);
  EXPECT_EQ(by[0].f1[3].mean, 1.0);

  seqs.resize(2);  // the labelled points alone: the cue gains nothing, the tie goes to off
  eval::TrainResult alone;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &alone).ok());
  EXPECT_EQ(alone.params.point.from_rest_frames, 0);

  // And the count itself: with the cue off, each busy sequence's hold is one false point.
  opt.grid.point_from_rest_frames = {0};
  seqs = {PointSequence("lab", "1", false, true), PointSequence("lab", "2", false, true),
          PointSequence("other", "1", true, false), PointSequence("other", "2", true, false)};
  eval::TrainResult off;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &off).ok());
  const auto by_off = eval::ByDataset(off.losocv);
  ASSERT_EQ(by_off.size(), 3u);
  EXPECT_EQ(by_off[1].false_alarms[3], 2);
  EXPECT_NEAR(by_off[1].FalsePointsPerMinute(), 2 / (2 * 180 / 30.0 / 60.0), 1e-9);
}

// The TestSequences are seven recordings of three users who are not named; their bodies tell
// them apart (hr2i_reader_test). A fold that left out one sequence would keep its user's other
// sequences: a fold leaves out one user's sequences together, chosen on everything else (HuPBA and
// the other two users), and they are still scored one sequence at a time.
TEST(Losocv, TheTestSequencesUsersAreLeftOutTogether) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  std::vector<eval::PreparedSequence> hupba, seqs;
  eval::ModelSources models;
  ASSERT_NO_FATAL_FAILURE(PrepareHupba(dir, extras, &hupba, &models));
  ingest::Dataset ts;
  ASSERT_TRUE(ingest::LoadDataset(extras + "/TestSequence", &ts).ok());
  ASSERT_EQ(ts.sequences.size(), 7u);
  seqs = hupba;
  for (const auto& s : ts.sequences) seqs.push_back(eval::Prepare(s));
  eval::TrainOptions opt;
  opt.face_method = "swings";
  opt.wave_method = "swings";
  for (const char* g :
       {"mu_face=7", "F=4", "D=10", "mu_wave=3", "alpha=0.5", "T_ea=2.3", "F_p=15",
        "swing_dominance=3", "swing_max_frames=45", "wave_max_swing_frames=45", "wave_dominance=1",
        "wave_forward_dominance=1", "wave_arc_min_height_m=0.3", "min_hand_hip_m=0.3:0.5:0.05"})
    ASSERT_TRUE(eval::OverrideGrid(g, &opt.grid).ok()) << g;
  eval::TrainResult all;
  ASSERT_TRUE(eval::Train(seqs, models, opt, &all).ok());
  std::vector<std::string> folds;
  for (const auto& f : all.folds) folds.push_back(f.left_out);
  EXPECT_EQ(folds,
            (std::vector<std::string>{"hupba/2", "hupba/3", "hupba/4", "hupba/5",
                                      "hr2i_test/user_a", "hr2i_test/user_b", "hr2i_test/user_c"}));
  eval::TrainOptions alone = opt;
  alone.cross_validate = false;
  int compared = 0;
  for (const auto& f : all.folds) {
    if (f.left_out.rfind("hr2i_test/", 0) != 0) continue;
    std::vector<eval::PreparedSequence> rest;
    for (const auto& s : seqs)
      if (eval::FoldOf(s) != f.left_out) rest.push_back(s);
    ASSERT_LT(rest.size(), seqs.size() - 1) << f.left_out << " holds more than one sequence";
    eval::TrainResult without;
    ASSERT_TRUE(eval::Train(rest, models, alone, &without).ok());
    EXPECT_EQ(f.params.point.min_hand_hip_m, without.params.point.min_hand_hip_m) << f.left_out;
    EXPECT_EQ(f.params.point.hold_radius_m, without.params.point.hold_radius_m) << f.left_out;
    EXPECT_EQ(f.params.wave.swings.amplitude_m, without.params.wave.swings.amplitude_m)
        << f.left_out;
    EXPECT_EQ(f.params.nod.swings.amplitude_deg, without.params.nod.swings.amplitude_deg)
        << f.left_out;
    ++compared;
  }
  EXPECT_EQ(compared, 3);
  int scored = 0;
  for (const auto& sub : all.losocv.gestures[0].subjects) scored += sub.rfind("hr2i_test/", 0) == 0;
  EXPECT_EQ(scored, 7) << "each TestSequence is still scored on its own";
}

}  // namespace
}  // namespace deixis

#include "deploy/evaluation/gesture_stats.h"

namespace deixis {
namespace {

// The figures the simulator's users are drawn from, on HuPBA: within what people physically do
// (the measured values, printed by `deixis gesture-stats`, are in docs/results.md).
TEST(GestureStats, HupbaFiguresAreThoseOfPeople) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  ingest::Dataset ds;
  ASSERT_TRUE(ingest::LoadDataset(dir, &ds).ok());
  const eval::GestureStats st = eval::MeasureGestures(ds.sequences);
  const auto& wave = st.by_gesture.at("wave");
  EXPECT_EQ(wave.at("duration_s").instances, 20);
  EXPECT_EQ(wave.at("duration_s").subjects, 4);
  EXPECT_GT(wave.at("frequency_hz").mean, 0.5);
  EXPECT_LT(wave.at("frequency_hz").mean, 2.5);
  EXPECT_GT(wave.at("hand_lateral_p2p_m").mean, 0.2);
  EXPECT_LT(wave.at("hand_lateral_p2p_m").mean, 1.0);
  EXPECT_GT(st.by_gesture.at("nod").at("head_pitch_p2p_deg").mean, 5);
  EXPECT_GT(st.by_gesture.at("negate").at("face_yaw_p2p_deg").mean, 20);
  EXPECT_GT(st.by_gesture.at("point_at").at("elbow_angle_rad").mean, 2.5);  // an outstretched arm
  EXPECT_EQ(st.by_gesture.at("point_at").at("duration_s").instances,
            20);  // 21 less seq 28's broken row
  // The range is the instances' own, which the subjects' means lie within; HuPBA's waves last
  // 1.3 to 3.6 s (labelled).
  for (const auto& [g, figures] : st.by_gesture)
    for (const auto& [name, sp] : figures) {
      EXPECT_LE(sp.min, sp.mean + 1e-9) << g << " " << name;
      EXPECT_GE(sp.max, sp.mean - 1e-9) << g << " " << name;
    }
  EXPECT_GT(wave.at("duration_s").min, 1.0);
  EXPECT_LT(wave.at("duration_s").max, 5.0);
  EXPECT_LT(wave.at("duration_s").min + 0.5, wave.at("duration_s").max);
}

// A point is measured on the arm held out, not on the one that moves most: a point is labelled over
// the hold, when the pointing arm is still and the other hand may fidget by the hip (8 of the 47
// recorded points; the moving-arm rule measured those hands, 0.12-0.20 m from the hip).
TEST(GestureStats, APointIsMeasuredOnTheArmHeldOut) {
  ingest::Sequence s;
  s.dataset = "hupba";
  s.name = "synthetic";
  s.subject = "hupba/9";
  using kinect::Joint;
  for (int i = 0; i < 60; ++i) {
    ingest::BodySample b;
    b.skeleton.tracked = true;
    b.skeleton.tracking.fill(kinect::Tracking::kTracked);
    for (auto& j : b.skeleton.joint) j = Eigen::Vector3f(0, 1.0f, 2.5f);
    auto& j = b.skeleton.joint;
    j[Joint::kHead] = {0, 1.6f, 2.5f};
    j[Joint::kNeck] = {0, 1.45f, 2.5f};
    j[Joint::kShoulderRight] = {-0.2f, 1.4f, 2.5f};
    j[Joint::kShoulderLeft] = {0.2f, 1.4f, 2.5f};
    j[Joint::kHipRight] = {-0.1f, 0.95f, 2.5f};
    j[Joint::kHipLeft] = {0.1f, 0.95f, 2.5f};
    // The right arm held out, still: down and forward at the floor, the hand 0.55 m from the hip.
    j[Joint::kElbowRight] = {-0.25f, 1.15f, 2.35f};
    j[Joint::kHandRight] = {-0.3f, 0.95f, 1.95f};
    // The left hand hangs by the hip and fidgets sideways and up and down by 5 cm.
    const float wiggle = 0.05f * static_cast<float>(std::sin(i * 0.5));
    j[Joint::kElbowLeft] = {0.22f, 1.12f, 2.5f};
    j[Joint::kHandLeft] = {0.2f + wiggle, 0.9f + wiggle, 2.45f};
    s.recording.frames.push_back(b);
  }
  s.labels.push_back({ingest::Gesture::kPointAt, 5, 54});
  const eval::GestureStats st = eval::MeasureGestures({s});
  const auto& point = st.by_gesture.at("point_at");
  const double right =
      (Eigen::Vector3f(-0.3f, 0.95f, 1.95f) - Eigen::Vector3f(-0.1f, 0.95f, 2.5f)).norm();
  EXPECT_NEAR(point.at("hand_hip_m").mean, right, 1e-3);
  // The pointing forearm's 26.4 degrees below the horizontal, not the hanging one's 85.
  EXPECT_NEAR(point.at("forearm_below_horizontal_deg").mean, 26.39, 0.1);
}

// The simulator's population (profiles/scenarios/population.yaml) is what gesture-stats measures on
// the four populations today: re-derived here, figure by figure, from the recordings.
TEST(GestureStats, TheCommittedPopulationIsTheRecordingsOwn) {
  DEIXIS_REQUIRE_DATA(hupba, "hr2i_hupba");
  DEIXIS_REQUIRE_DATA(utk, "utkinect_action3d");
  DEIXIS_REQUIRE_DATA(msr, "msr_action3d");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  std::vector<ingest::Sequence> seqs;
  for (const std::string& d : {hupba, utk, msr, extras + "/TestSequence"}) {
    ingest::Dataset ds;
    ASSERT_TRUE(ingest::LoadDataset(d, &ds).ok()) << d;
    for (auto& s : ds.sequences) seqs.push_back(std::move(s));
  }
  const sim::Population now = eval::PopulationFrom(eval::MeasureGestures(seqs), "");
  sim::Population committed;
  const Status st = sim::ReadPopulation(
      std::string(DEIXIS_SOURCE_DIR) + "/profiles/scenarios/population.yaml", &committed);
  ASSERT_TRUE(st.ok()) << st.message();
  const std::pair<const sim::Population::Spread*, const sim::Population::Spread*> pairs[] = {
      {&now.wave_s, &committed.wave_s},
      {&now.wave_hz, &committed.wave_hz},
      {&now.bent_swing_rad, &committed.bent_swing_rad},
      {&now.straight_swing_rad, &committed.straight_swing_rad},
      {&now.straight_centre_rad, &committed.straight_centre_rad},
      {&now.nod_s, &committed.nod_s},
      {&now.nod_hz, &committed.nod_hz},
      {&now.nod_face_deg, &committed.nod_face_deg},
      {&now.shake_s, &committed.shake_s},
      {&now.shake_hz, &committed.shake_hz},
      {&now.shake_face_deg, &committed.shake_face_deg},
      {&now.point_hold_s, &committed.point_hold_s},
      {&now.point_elbow_rad, &committed.point_elbow_rad},
      {&now.point_hand_hip_m, &committed.point_hand_hip_m},
      {&now.bent_hand_m, &committed.bent_hand_m},
      {&now.bent_rise, &committed.bent_rise},
      {&now.wave_half_swings, &committed.wave_half_swings},
      {&now.nod_half_swings, &committed.nod_half_swings},
      {&now.shake_half_swings, &committed.shake_half_swings}};
  int k = 0;
  for (const auto& [a, b] : pairs) {
    ASSERT_TRUE(std::isfinite(a->mean)) << "figure " << k;
    EXPECT_NEAR(a->mean, b->mean, 1e-4)
        << "figure " << k << ": regenerate with deixis gesture-stats --population";
    EXPECT_NEAR(a->sd, b->sd, 1e-4) << "figure " << k;
    ++k;
  }
  EXPECT_NEAR(now.straight_arm_share, committed.straight_arm_share, 1e-4);
  EXPECT_NEAR(now.two_handed_share, committed.two_handed_share, 1e-4);
  EXPECT_NEAR(now.bent_outward_first_share, committed.bent_outward_first_share, 1e-4);
  EXPECT_NEAR(now.straight_outward_first_share, committed.straight_outward_first_share, 1e-4);
  EXPECT_GT(committed.straight_arm_share + committed.two_handed_share, 0.2);
}

}  // namespace
}  // namespace deixis
