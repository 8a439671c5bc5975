// The wave recogniser of wave_swings.h: every style of wave is one, claps, punches and throws are
// not; on synthetic hands first (each rule on its own), then on the real recordings of each
// dataset.
#include "operators/gestures/wave_swings.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "deploy/evaluation/recognition_eval.h"
#include "operators/datasets/datasets.h"
#include "operators/gestures/features.h"
#include "tests/operators/data_dir.h"

namespace deixis {
namespace {

using gestures::WaveSwingParams;
using gestures::WaveSwings;

constexpr float kPi = static_cast<float>(M_PI);

// A person at the origin facing the sensor (forward −z), turned by `yaw` about the vertical.
struct Body {
  float yaw = 0;
  Eigen::Vector3f World(const Eigen::Vector3f& p) const {
    return Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()) * p + Eigen::Vector3f(0, 0, 2.5f);
  }
};

// Hand positions about the right shoulder (x lateral to the person's right, y up, z towards the
// sensor) for frame i; the left hand's likewise about the left shoulder, or at rest.
using HandPath = std::function<Eigen::Vector3f(int)>;

std::vector<WaveSwings::Event> Waves(const WaveSwingParams& p, const HandPath& right,
                                     const HandPath& left, int frames, Body body = {}) {
  const Eigen::Vector3f sr(0.18f, 0.45f, 0), sl(-0.18f, 0.45f, 0);
  WaveSwings rec(p), rec_left(p);
  std::vector<WaveSwings::Event> ev;
  for (int i = 0; i < frames; ++i) {
    WaveSwings::Sample s;
    s.valid = s.other_valid = true;
    // The sensor's frame: the person's right is +x for a person facing it (x to the sensor's left).
    s.shoulder = body.World(sr);
    s.hand = body.World(sr + right(i));
    s.other_hand = body.World(sl + left(i));
    s.lateral = (body.World(sr) - body.World(sl)).normalized();
    rec.Push(i, s, &ev);
    WaveSwings::Sample o = s;
    std::swap(o.hand, o.other_hand);
    o.shoulder = body.World(sl);
    rec_left.Push(i, o, &ev);
  }
  rec.Flush(&ev);
  rec_left.Flush(&ev);
  return ev;
}

bool Recognised(const std::vector<WaveSwings::Event>& ev) {
  for (const auto& e : ev)
    if (e.type == WaveSwings::Event::Type::kRecognized) return true;
  return false;
}

HandPath Rest() {
  return [](int) { return Eigen::Vector3f(0, -0.6f, 0); };
}
// A bent-elbow wave: the forearm upright, swinging ±amp about the elbow at shoulder height.
HandPath BentElbow(float amp, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    return Eigen::Vector3f(0.15f + amp * std::sin(2 * kPi * (i - from) / period), 0.25f, -0.1f);
  };
}
// A straight arm over the head, swinging about the shoulder.
HandPath StraightArm(float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float a = 0.5f * std::sin(2 * kPi * (i - from) / period);  // ±0.5 rad from upright
    return Eigen::Vector3f(0.65f * std::sin(a), 0.65f * std::cos(a), 0);
  };
}
// Both arms from the hips up over the head and down again in the frontal plane (UTKinect, MSR
// a11): `side` +1 right, −1 left (mirrored).
HandPath Arc(float side, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float a = 0.5f * kPi * (1 - std::cos(2 * kPi * (i - from) / period));  // 0 down .. π up
    return Eigen::Vector3f(side * 0.6f * std::sin(a), -0.6f * std::cos(a), -0.05f);
  };
}
// Clapping in front of the chest: each hand from 35 cm out to the middle and back.
HandPath Clap(float side, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float out = 0.5f * (1 + std::cos(2 * kPi * (i - from) / period));
    return Eigen::Vector3f(side * (0.35f * out - 0.17f), -0.25f, -0.35f);
  };
}
// Punching forward at shoulder height, a few times (the hand drifts a little sideways).
HandPath Punch(float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float out = 0.5f * (1 - std::cos(2 * kPi * (i - from) / period));
    return Eigen::Vector3f(-0.12f * out, -0.05f, -0.15f - 0.5f * out);
  };
}

// Drawing an X in the air over the shoulder: from the upper left down to the lower right, up to
// the upper right, down to the lower left, and again; the hand goes up and down more than sideways.
HandPath DrawX(int stroke, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const int k = (i - from) % (3 * stroke);
    const float t = static_cast<float>(k % stroke) / stroke;
    Eigen::Vector3f tl(-0.2f, 0.45f, -0.3f), br(0.2f, -0.35f, -0.3f), tr(0.2f, 0.45f, -0.3f),
        bl(-0.2f, -0.35f, -0.3f);
    if (k < stroke) return Eigen::Vector3f(tl + t * (br - tl));
    if (k < 2 * stroke) return Eigen::Vector3f(br + t * (tr - br));
    return Eigen::Vector3f(tr + t * (bl - tr));
  };
}
// The horizontal arm wave (MSR Action3D a02): the outstretched arm sweeps across the chest, 25 cm
// below the shoulder, 70 cm from side to side, barely going up or down.
HandPath Sweep(float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float c = std::sin(2 * kPi * (i - from) / period);
    return Eigen::Vector3f(0.35f * c, -0.25f + 0.04f * c * c, -0.45f);
  };
}

WaveSwingParams Params() {
  WaveSwingParams p;
  p.amplitude_m = 0.12f;
  p.min_swings = 2;
  p.max_swing_frames = 45;
  p.min_height_m = -0.1f;
  p.dominance = 1.0f;
  p.arc_min_height_m = 0.3f;
  return p;
}

TEST(WaveSwings, EveryStyleOfWaveIsAWave) {
  EXPECT_TRUE(Recognised(Waves(Params(), BentElbow(0.15f, 30, 30, 150), Rest(), 200)))
      << "bent elbow";
  EXPECT_TRUE(Recognised(Waves(Params(), StraightArm(36, 30, 150), Rest(), 200))) << "straight arm";
  EXPECT_TRUE(Recognised(Waves(Params(), Rest(), StraightArm(36, 30, 150), 200))) << "left hand";
  EXPECT_TRUE(Recognised(Waves(Params(), Arc(1, 60, 30, 210), Arc(-1, 60, 30, 210), 260)))
      << "two-handed arcs";
  EXPECT_TRUE(Recognised(Waves(Params(), BentElbow(0.15f, 80, 30, 300), Rest(), 350)))
      << "slow (2.7 s a wave)";
  EXPECT_TRUE(Recognised(Waves(Params(), BentElbow(0.15f, 16, 30, 120), Rest(), 160)))
      << "fast (0.5 s a wave)";
}

TEST(WaveSwings, AWaveAtAnAngleToTheSensorIsStillAWave) {
  for (float deg : {-60.0f, -30.0f, 30.0f, 60.0f}) {
    Body b;
    b.yaw = deg * kPi / 180;
    EXPECT_TRUE(Recognised(Waves(Params(), BentElbow(0.15f, 30, 30, 150), Rest(), 200, b)))
        << deg << "°";
  }
}

TEST(WaveSwings, ClapsPunchesAndALoweredHandAreNot) {
  EXPECT_FALSE(Recognised(Waves(Params(), Clap(1, 20, 30, 150), Clap(-1, 20, 30, 150), 200)))
      << "clap";
  EXPECT_FALSE(Recognised(Waves(Params(), Punch(24, 30, 150), Rest(), 200))) << "punch";
  // A hand swinging sideways at the hip (a tennis swing's height): not raised.
  auto low = [](int i) {
    return Eigen::Vector3f(0.15f + 0.3f * std::sin(2 * kPi * i / 30.0f), -0.55f, -0.1f);
  };
  EXPECT_FALSE(Recognised(Waves(Params(), low, Rest(), 200))) << "at the hip";
  // Swings smaller than the amplitude.
  EXPECT_FALSE(Recognised(Waves(Params(), BentElbow(0.04f, 30, 30, 150), Rest(), 200))) << "tiny";
}

TEST(WaveSwings, AnArcMustGoSidewaysMoreThanUpAndDown) {
  WaveSwingParams p = Params();
  p.amplitude_m = 0.2f;
  p.max_swing_frames = 60;
  // Without the arc's dominance test the strokes of an X over the shoulder are arcs.
  EXPECT_TRUE(Recognised(Waves(p, DrawX(15, 30, 210), Rest(), 260)))
      << "arcs without a dominance test";
  p.arc_dominance = 1.0f;
  EXPECT_FALSE(Recognised(Waves(p, DrawX(15, 30, 210), Rest(), 260))) << "drawing an X";
  EXPECT_TRUE(Recognised(Waves(p, StraightArm(36, 30, 150), Rest(), 200))) << "straight arm";
  EXPECT_TRUE(Recognised(Waves(p, Arc(1, 60, 30, 210), Arc(-1, 60, 30, 210), 260)))
      << "two-handed arcs";
}

// A wide X drawn in the air, as MSR Action3D's a07 s02 e02 draws it: 0.9 m from side to side and
// 0.45 m up and down, so that each stroke passes the arc's dominance test. One swing goes up on
// the left and down the diagonal to the lower right, the next up on the right and down the other
// diagonal: two paths, crossing in the middle.
HandPath WideX(int stroke, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const int k = (i - from) % (4 * stroke);
    const float t = static_cast<float>(k % stroke) / stroke;
    const Eigen::Vector3f tl(-0.45f, 0.45f, -0.3f), br(0.45f, 0.0f, -0.3f), tr(0.45f, 0.45f, -0.3f),
        bl(-0.45f, 0.0f, -0.3f);
    if (k < stroke) return Eigen::Vector3f(tl + t * (br - tl));
    if (k < 2 * stroke) return Eigen::Vector3f(br + t * (tr - br));
    if (k < 3 * stroke) return Eigen::Vector3f(tr + t * (bl - tr));
    return Eigen::Vector3f(bl + t * (tl - bl));
  };
}

// The same hand path with the jitter of a Kinect joint (±2 cm, uniform, per frame and axis).
HandPath Jittered(HandPath path, unsigned seed) {
  auto rng = std::make_shared<std::mt19937>(seed);
  auto noise = std::make_shared<std::vector<Eigen::Vector3f>>();
  return [=](int i) {
    std::uniform_real_distribution<float> u(-0.02f, 0.02f);
    while (static_cast<int>(noise->size()) <= i) noise->emplace_back(u(*rng), u(*rng), u(*rng));
    return Eigen::Vector3f(path(i) + (*noise)[i]);
  };
}

TEST(WaveSwings, ASwingMustGoBackAlongThePathOfTheOneBefore) {
  WaveSwingParams p = Params();
  p.amplitude_m = 0.2f;
  p.max_swing_frames = 60;
  p.arc_dominance = 1.0f;
  EXPECT_TRUE(Recognised(Waves(p, WideX(10, 30, 230), Rest(), 280)))
      << "a wide X's strokes pass every test of their shape";
  p.retrace = 0.15f;
  EXPECT_FALSE(Recognised(Waves(p, WideX(10, 30, 230), Rest(), 280)))
      << "and do not go back along each other's path";
  // Every style of wave goes to and fro along one path, jitter and all.
  p.amplitude_m = 0.12f;
  p.arc_dominance = 0.0f;
  for (unsigned seed : {1u, 2u, 3u}) {
    EXPECT_TRUE(Recognised(Waves(p, Jittered(BentElbow(0.15f, 30, 30, 150), seed), Rest(), 200)))
        << "bent elbow, seed " << seed;
    EXPECT_TRUE(Recognised(Waves(p, Jittered(StraightArm(36, 30, 150), seed), Rest(), 200)))
        << "straight arm, seed " << seed;
    EXPECT_TRUE(Recognised(Waves(p, Jittered(Arc(1, 60, 30, 210), seed),
                                 Jittered(Arc(-1, 60, 30, 210), seed + 10), 260)))
        << "two-handed arcs, seed " << seed;
    EXPECT_TRUE(Recognised(Waves(p, Jittered(BentElbow(0.15f, 80, 30, 300), seed), Rest(), 350)))
        << "slow, seed " << seed;
  }
}

// A brief bent-elbow wave as the raised hand makes it when it arrives in the middle of its swing:
// in by half the swing, out the whole of it to the far side, back in, and down. The second swing
// retraces the first where their ranges overlap and goes on beyond where the first set off; it
// is still the same to and fro (until 2026-12-22 its outer half, away from the first's path, made
// it a new run and the wave was one swing short).
HandPath FromTheMiddle(int from) {
  // Turning points (x, frame); the hand held at the shoulder's height, 10 cm in front.
  struct Key {
    float x;
    int at;
  };
  const std::vector<Key> keys = {
      {0.35f, from + 10}, {0.0f, from + 25}, {0.65f, from + 50}, {0.05f, from + 75}};
  return [=](int i) {
    if (i < from || i >= from + 85) return Eigen::Vector3f(0, -0.6f, 0);
    if (i < keys[0].at) {  // the raise, from the hanging arm
      const float t = static_cast<float>(i - from) / (keys[0].at - from);
      return Eigen::Vector3f(t * keys[0].x, -0.6f + t * 0.85f, -0.1f * t);
    }
    for (size_t k = 0; k + 1 < keys.size(); ++k)
      if (i < keys[k + 1].at) {
        const float t = static_cast<float>(i - keys[k].at) / (keys[k + 1].at - keys[k].at);
        const float e = 0.5f - 0.5f * std::cos(kPi * t);
        return Eigen::Vector3f(keys[k].x + e * (keys[k + 1].x - keys[k].x), 0.25f, -0.1f);
      }
    const float t = static_cast<float>(i - keys.back().at) / 10.0f;  // the lowering
    return Eigen::Vector3f(keys.back().x, 0.25f - t * 0.85f, -0.1f * (1 - t));
  };
}

TEST(WaveSwings, ASwingMayGoOnBeyondWhereTheOneBeforeSetOff) {
  WaveSwingParams p = Params();
  p.amplitude_m = 0.28f;
  p.min_height_m = 0.0f;
  p.retrace = 0.15f;
  EXPECT_TRUE(Recognised(Waves(p, FromTheMiddle(30), Rest(), 160)));
  EXPECT_TRUE(Recognised(Waves(p, Jittered(FromTheMiddle(30), 4), Rest(), 160))) << "jittered";
  p.retrace = 0.0f;
  EXPECT_TRUE(Recognised(Waves(p, FromTheMiddle(30), Rest(), 160))) << "without the retrace test";
}

TEST(WaveSwings, ASweepAcrossTheChestCountsOnlyWhenSweepsAreOn) {
  WaveSwingParams p = Params();
  p.min_height_m = 0.0f;
  p.amplitude_m = 0.2f;
  EXPECT_FALSE(Recognised(Waves(p, Sweep(30, 30, 150), Rest(), 200)))
      << "below the shoulder, sweeps off";
  p.sweep_dominance = 3.0f;
  p.sweep_min_height_m = -0.35f;
  EXPECT_TRUE(Recognised(Waves(p, Sweep(30, 30, 150), Rest(), 200))) << "the horizontal arm wave";
  // Still not at the hip, nor two hands clapping at the chest.
  auto low = [](int i) {
    return Eigen::Vector3f(0.3f * std::sin(2 * kPi * i / 30.0f), -0.55f, -0.1f);
  };
  EXPECT_FALSE(Recognised(Waves(p, low, Rest(), 200))) << "at the hip";
  EXPECT_FALSE(Recognised(Waves(p, Clap(1, 20, 30, 150), Clap(-1, 20, 30, 150), 200))) << "clap";
}

// A bent-elbow wave as a forearm (30 cm) turning ±1.2 rad about the elbow: the hand is `top` m over
// the shoulder when upright and 19 cm lower at either end of the swing, 10 cm lower on average.
HandPath AboutTheElbow(float top, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float a = 1.2f * std::sin(2 * kPi * (i - from) / period);
    const float r = 0.3f;
    const Eigen::Vector3f elbow(0.15f, top - r, -0.1f);
    return Eigen::Vector3f(elbow + Eigen::Vector3f(r * std::sin(a), r * std::cos(a), 0));
  };
}

TEST(WaveSwings, AHeldUpHandMayDipBelowTheShoulderAtTheEndsOfItsSwings) {
  WaveSwingParams p = Params();
  p.min_height_m = 0.0f;
  p.amplitude_m = 0.2f;
  p.dominance = 1.0f;
  // Up on average (4 cm), 5 cm under the shoulder at the ends: a wave (the lowest frame ended it).
  EXPECT_TRUE(Recognised(Waves(p, AboutTheElbow(0.14f, 30, 30, 150), Rest(), 200)));
  // The same swing 14 cm lower, the hand under the shoulder on average: not held up.
  EXPECT_FALSE(Recognised(Waves(p, AboutTheElbow(0.0f, 30, 30, 150), Rest(), 200)));
}

TEST(WaveSwings, ASwingGoingForwardAlmostAsFarAsSidewaysIsNotAWave) {
  // 50 cm sideways and 35 cm forward and back at shoulder height (MSR Action3D's forward punches
  // and hand catches), against a wave's 80 cm sideways and 40 cm forward.
  auto swing = [](float side, float fwd) {
    return [=](int i) {
      const float c = std::sin(2 * kPi * i / 30.0f);
      return Eigen::Vector3f(0.1f + side * c, 0.1f, -0.2f - fwd * c * c);
    };
  };
  WaveSwingParams p = Params();
  p.forward_dominance = 1.0f;
  EXPECT_TRUE(Recognised(Waves(p, swing(0.25f, 0.35f), Rest(), 200))) << "forward 1.0";
  p.forward_dominance = 1.5f;
  EXPECT_FALSE(Recognised(Waves(p, swing(0.25f, 0.35f), Rest(), 200))) << "punch, forward 1.5";
  EXPECT_TRUE(Recognised(Waves(p, swing(0.4f, 0.4f), Rest(), 200))) << "wave, forward 1.5";
}

// MSR Action3D's tracker turns the whole torso with an arm swept across it (a02_s02_e01: the
// shoulder line at -13 degrees at rest, then between -24 and -57 in step with the hand, 0.4 s a
// swing). In each frame's own axes the outstretched hand then seems to go forward and back
// almost as far as sideways; in their median over a second (features::BodyAxesMedian, what
// skeleton_features publishes) it goes sideways.
std::vector<WaveSwings::Event> TwistedSweep(const WaveSwingParams& p, int median_frames) {
  WaveSwings rec(p);
  features::BodyAxesMedian median(median_frames);
  std::vector<WaveSwings::Event> ev;
  const Eigen::Vector3f shoulder(0.18f, 0.45f, 2.5f);
  for (int i = 0; i < 150; ++i) {
    const bool waving = i >= 30 && i < 126;
    const float c = waving ? std::sin(2 * kPi * (i - 30) / 24.0f) : 0.0f;
    const float yaw = waving ? -0.7f - 0.3f * c : -0.23f;
    features::BodyAxes axes;
    axes.valid = true;
    axes.lateral = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()) * Eigen::Vector3f::UnitX();
    WaveSwings::Sample s;
    s.valid = true;
    s.shoulder = shoulder;
    s.hand = shoulder +
             (waving ? Eigen::Vector3f(0.42f * c, 0.05f, -0.5f) : Eigen::Vector3f(0, -0.6f, 0));
    s.lateral = median.Push(axes).lateral;
    rec.Push(i, s, &ev);
  }
  rec.Flush(&ev);
  return ev;
}

TEST(WaveSwings, ATorsoTwistedByTheTrackerInStepWithTheArmDoesNotHideAWave) {
  WaveSwingParams p = Params();
  p.forward_dominance = 1.5f;
  EXPECT_FALSE(Recognised(TwistedSweep(p, 1))) << "each frame's own axes";
  EXPECT_TRUE(Recognised(TwistedSweep(p, features::kBodyAxesMedianFrames)))
      << "the median axes of a second";
}

// A brief bent-elbow wave as most people make it: the hand raised in front of the body (the inner
// end), one swing out and one back, then lowered in front, drifting on inwards.
HandPath BriefWaveFromTheFront(int from, bool back) {
  return [=](int i) {
    const int raise = 8, swing = 25, lower = 8;
    const int k = i - from;
    if (k < 0) return Eigen::Vector3f(0, -0.6f, 0);
    if (k < raise) return Eigen::Vector3f(0, -0.6f + 0.85f * k / raise, -0.1f);
    const float out = 0.35f;
    if (k < raise + swing) return Eigen::Vector3f(out * (k - raise) / swing, 0.25f, -0.1f);
    const int turns = back ? 2 : 1;
    if (k < raise + turns * swing)
      return Eigen::Vector3f(out * (1.0f - static_cast<float>(k - raise - swing) / swing), 0.25f,
                             -0.1f);
    const float x0 = back ? 0.0f : out;
    const int l = k - raise - turns * swing;
    if (l < lower) return Eigen::Vector3f(x0 - 0.08f * l / lower, 0.25f - 0.85f * l / lower, -0.1f);
    return Eigen::Vector3f(x0 - 0.08f, -0.6f, -0.1f);
  };
}

TEST(WaveSwings, ABriefWaveEndsWhereTheHandIsLoweredWhenLoweredEndsIsOn) {
  WaveSwingParams p = Params();
  // One swing out and one back, lowered from the inner end: the hand never comes back sideways.
  p.lowered_ends = 0;
  EXPECT_FALSE(Recognised(Waves(p, BriefWaveFromTheFront(20, true), Rest(), 150)))
      << "the second swing is never confirmed without the rule";
  p.lowered_ends = 1;
  EXPECT_TRUE(Recognised(Waves(p, BriefWaveFromTheFront(20, true), Rest(), 150)));
  // One swing out only, lowered from the outer end: one swing is no wave, with the rule or not.
  EXPECT_FALSE(Recognised(Waves(p, BriefWaveFromTheFront(20, false), Rest(), 150)));
  // A hand raised, held still and lowered is no wave either.
  auto held = [](int i) {
    return i >= 20 && i < 80 ? Eigen::Vector3f(0.1f, 0.25f, -0.1f) : Eigen::Vector3f(0, -0.6f, 0);
  };
  EXPECT_FALSE(Recognised(Waves(p, held, Rest(), 150)));
}

TEST(FrameQueue, KeepsItsOrderThroughDropsAndCompaction) {
  gestures::FrameQueue<int> q;
  int next = 0, first = 0;
  std::mt19937 rng(7);
  for (int round = 0; round < 2000; ++round) {
    for (int k = static_cast<int>(rng() % 5); k > 0; --k) q.push_back(next++);
    const size_t drop = q.empty() ? 0 : rng() % (q.size() + 1) / 2;
    q.drop_front(drop);
    first += static_cast<int>(drop);
    ASSERT_EQ(q.size(), static_cast<size_t>(next - first));
    for (size_t k = 0; k < q.size(); ++k) ASSERT_EQ(q[k], first + static_cast<int>(k));
    if (!q.empty()) {
      EXPECT_EQ(q.front(), first);
      EXPECT_EQ(q.back(), next - 1);
      EXPECT_EQ(*q.begin(), first);
      EXPECT_EQ(q.end() - q.begin(), static_cast<std::ptrdiff_t>(q.size()));
    }
  }
  EXPECT_GT(next, 1000);
  q.clear();
  EXPECT_TRUE(q.empty());
}

TEST(BodyAxesMedian, KeepsAPersonsOwnAngleAndIgnoresAOneFrameTwist) {
  features::BodyAxesMedian median(30);
  auto at = [](float yaw) {
    features::BodyAxes a;
    a.valid = true;
    a.lateral = Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()) * Eigen::Vector3f::UnitX();
    return a;
  };
  features::BodyAxes out;
  for (int i = 0; i < 40; ++i) out = median.Push(at(0.7f));  // standing 40 degrees to the sensor
  EXPECT_NEAR(out.lateral.dot(at(0.7f).lateral), 1.0f, 1e-5f);
  out = median.Push(at(-0.3f));  // one frame's twist
  EXPECT_NEAR(out.lateral.dot(at(0.7f).lateral), 1.0f, 1e-5f);
  EXPECT_NEAR(out.lateral.norm(), 1.0f, 1e-5f);
  // Turned for good: followed within the window.
  for (int i = 0; i < 20; ++i) out = median.Push(at(-0.3f));
  EXPECT_NEAR(out.lateral.dot(at(-0.3f).lateral), 1.0f, 1e-3f);
  // Frames without axes pass through as they are; a window of them empties it.
  features::BodyAxes none;
  EXPECT_FALSE(median.Push(none).valid);
  for (int i = 0; i < 30; ++i) median.Push(none);
  EXPECT_NEAR(median.Push(at(1.2f)).lateral.dot(at(1.2f).lateral), 1.0f, 1e-5f);
}

TEST(WaveSwings, AnAnnouncedWaveGoesOnThroughOneOddSwing) {
  // Three swings, one too far forward (a 60 cm reach towards the sensor), three more.
  auto path = [](int i) {
    if (i < 30 || i >= 30 + 7 * 15) return Eigen::Vector3f(0, -0.6f, 0);
    const int k = (i - 30) / 15;
    const float c = std::sin(kPi * ((i - 30) % 30) / 15.0f - 0.5f * kPi);
    const float t = std::sin(kPi * ((i - 30) % 15) / 15.0f);
    return Eigen::Vector3f(0.15f + 0.2f * c, 0.25f, -0.1f - (k == 3 ? 0.6f * t : 0.0f));
  };
  WaveSwingParams p = Params();
  p.forward_dominance = 1.0f;
  auto ended = [&](const WaveSwingParams& q) {
    std::vector<WaveSwings::Event> out;
    for (const auto& e : Waves(q, path, Rest(), 200))
      if (e.type == WaveSwings::Event::Type::kEnded) out.push_back(e);
    return out;
  };
  p.odd_swings = 0;
  const auto cut = ended(p);
  p.odd_swings = 1;
  const auto whole = ended(p);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_GE(whole[0].end, 30 + 6 * 15) << "through the odd swing to the last";
  EXPECT_EQ(cut.size(), 2u) << "without: the odd swing cuts it in two";
}

TEST(WaveSwings, AnAnnouncedWaveGoesOnAtTheWaversSlowerPace) {
  // Two brisk swings of 20 frames, then five slow ones of 55: longer than the 45 frames a swing
  // may last before the wave is announced (UTKinect's whole-arm waves slow down as they go on).
  auto path = [](int i) {
    constexpr int kBrisk = 20, kSlow = 55, kStart = 30, kSlowFrom = kStart + 2 * kBrisk;
    if (i < kStart || i >= kSlowFrom + 5 * kSlow) return Eigen::Vector3f(0, -0.6f, 0);
    // Turning points at the ends of each swing: x = 0.15 -/+ 0.2.
    const float phase = i < kSlowFrom ? static_cast<float>(i - kStart) / kBrisk
                                      : 2.0f + static_cast<float>(i - kSlowFrom) / kSlow;
    return Eigen::Vector3f(0.15f - 0.2f * std::cos(kPi * phase), 0.25f, -0.1f);
  };
  WaveSwingParams p = Params();
  auto ended = [&](const WaveSwingParams& q) {
    std::vector<WaveSwings::Event> out;
    for (const auto& e : Waves(q, path, Rest(), 450))
      if (e.type == WaveSwings::Event::Type::kEnded) out.push_back(e);
    return out;
  };
  const auto cut = ended(p);
  p.continue_factor = 1.5f;
  const auto whole = ended(p);
  ASSERT_EQ(cut.size(), 1u);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_LT(cut[0].end, 30 + 2 * 20 + 2 * 55) << "the same limit: cut after the brisk swings";
  EXPECT_GE(whole[0].end, 30 + 2 * 20 + 4 * 55) << "half as long again: the whole waving";
  EXPECT_EQ(whole[0].begin, cut[0].begin);
}

TEST(WaveSwings, AnnouncedWithinTwoSwingsAndReportsTheWholeWaving) {
  const auto ev = Waves(Params(), BentElbow(0.15f, 30, 30, 150), Rest(), 200);
  ASSERT_EQ(ev.size(), 2u);
  ASSERT_EQ(ev[0].type, WaveSwings::Event::Type::kRecognized);
  // The hand is up at 30 and first turns at the top of its swing (a quarter period later); two
  // swings are one period more, and a turning point is known once the hand has come back by the
  // amplitude (a little under a quarter period): by 30 + 8 + 30 + 10 frames.
  EXPECT_LE(ev[0].end, 30 + 8 + 30 + 10);
  ASSERT_EQ(ev[1].type, WaveSwings::Event::Type::kEnded);
  EXPECT_LE(ev[1].begin, 32);         // from the raise of the hand
  EXPECT_GE(ev[1].end, 140);          // to its last swing
  EXPECT_GT(ev[1].confidence, 0.3f);  // swings of 30 cm against a 12 cm amplitude
  EXPECT_LE(ev[1].confidence, 1.0f);
}

// A bent-elbow wave as HuPBA's people make it: the hand raised (frames 20-30) and held (to 50),
// two and a half back-and-forths about the centre (50-125, the last swing back to the centre),
// held there (to 150) and lowered (to 160), drifting on in the direction of the last swing.
HandPath RaisedHeldWaveHeldLowered() {
  return [](int i) {
    const float cx = 0.15f, up = 0.25f;
    if (i < 20) return Eigen::Vector3f(0, -0.6f, -0.1f);
    if (i < 30) return Eigen::Vector3f(cx * (i - 20) / 10, -0.6f + 0.85f * (i - 20) / 10, -0.1f);
    if (i < 50) return Eigen::Vector3f(cx, up, -0.1f);
    if (i < 125) return Eigen::Vector3f(cx + 0.15f * std::sin(2 * kPi * (i - 50) / 30), up, -0.1f);
    if (i < 150) return Eigen::Vector3f(cx, up, -0.1f);
    if (i < 160)
      return Eigen::Vector3f(cx - 0.1f * (i - 150) / 10, up - 0.85f * (i - 150) / 10, -0.1f);
    return Eigen::Vector3f(cx - 0.1f, -0.6f, -0.1f);
  };
}

TEST(WaveSwings, MotionBoundsReportTheSwingingAloneAsHuPBALabelsIt) {
  WaveSwingParams p = Params();
  auto ended = [&](int motion_bounds) {
    p.motion_bounds = motion_bounds;
    for (const auto& e : Waves(p, RaisedHeldWaveHeldLowered(), Rest(), 220))
      if (e.type == WaveSwings::Event::Type::kEnded) return e;
    ADD_FAILURE() << "no wave with motion_bounds " << motion_bounds;
    return WaveSwings::Event{};
  };
  const WaveSwings::Event raised = ended(0), motion = ended(1);
  // From the raise to the lowering: the hand is above min_height_m from frame 28 to 152.
  EXPECT_LE(raised.begin, 30);
  EXPECT_GE(raised.end, 140);
  // The swinging alone: from frame 50, where the hand set off, to 125, where it came back to the
  // centre; not the hold after it nor the lowering that drifts on the same way.
  EXPECT_NEAR(motion.begin, 50, 2);
  EXPECT_NEAR(motion.end, 125, 3);
  // The same detection otherwise: announced at the same frame.
  p.motion_bounds = 0;
  const auto a = Waves(p, RaisedHeldWaveHeldLowered(), Rest(), 220);
  p.motion_bounds = 1;
  const auto b = Waves(p, RaisedHeldWaveHeldLowered(), Rest(), 220);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a[0].end, b[0].end) << "the announcement's frame";
}

// A body lost for up to a longest swing (a Kinect drops a body for 0.2-1 s now and then; the
// simulator does so half a time a minute) is a pause in the waving; lost for longer, what came
// before does not go on after it. A NaN hand is a frame not seen.
TEST(WaveSwings, LostTrackingAndNaNsEndAWaveWithoutCrashing) {
  const auto waves = [](int lost) {
    WaveSwings rec(Params());  // max_swing_frames 45
    std::vector<WaveSwings::Event> ev;
    const HandPath wave = BentElbow(0.15f, 30, 0, 1000);
    for (int i = 0; i < 300; ++i) {
      WaveSwings::Sample s;
      s.valid = !(i >= 120 && i < 120 + lost);
      s.shoulder = {0.18f, 0.45f, 2.5f};
      s.hand = s.shoulder + wave(i);
      if (i == 200) s.hand.x() = std::nanf("");
      rec.Push(i, s, &ev);
    }
    rec.Flush(&ev);
    int recognised = 0;
    for (const auto& e : ev) recognised += e.type == WaveSwings::Event::Type::kRecognized;
    return recognised;
  };
  EXPECT_EQ(waves(30), 1) << "one wave through a second without the body";
  EXPECT_EQ(waves(60), 2) << "two seconds lost split it into two waves";
}
// Both hands crossing in and out just above the head, 15-25 cm over the shoulders, never high
// enough for an arc (UTKinect s05's two-handed wave): `side` +1 right, -1 left (mirrored).
HandPath CrossingOverTheHead(float side, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float c = std::cos(2 * kPi * (i - from) / period);
    return Eigen::Vector3f(side * (0.1f + 0.3f * c), 0.2f + 0.05f * c * c, -0.3f);
  };
}

TEST(WaveSwings, HandsCrossingOverTheHeadAreAWaveWhenMirroredSwingsMayBeHeldUp) {
  WaveSwingParams p = Params();
  const auto crossing = [&] {
    return Waves(p, CrossingOverTheHead(1, 40, 30, 230), CrossingOverTheHead(-1, 40, 30, 230), 280);
  };
  const auto clap = [&] { return Waves(p, Clap(1, 20, 30, 150), Clap(-1, 20, 30, 150), 200); };
  EXPECT_EQ(p.mirror_min_height_m, 1.0f) << "off unless chosen";
  EXPECT_FALSE(Recognised(crossing())) << "the mirror test takes it for a clap";
  for (float h : {0.1f, 0.0f}) {
    p.mirror_min_height_m = h;
    EXPECT_TRUE(Recognised(crossing())) << h;
    EXPECT_FALSE(Recognised(clap())) << "a clap in front of the chest, " << h;
  }
  p.mirror_min_height_m = 0.3f;  // higher than the hands go
  EXPECT_FALSE(Recognised(crossing()));
}

// Both fists swinging sideways together at shoulder height, the body turning with them (MSR
// Action3D's side-boxing): `share` of the right hand's travel for the left, the same way.
HandPath Turning(float share, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    return Eigen::Vector3f(share * 0.3f * std::sin(2 * kPi * (i - from) / period), -0.05f, -0.3f);
  };
}
// A clap in which one hand does most of the travel: the other comes `share` of the way.
HandPath ShortClap(float side, float share, float period, int from, int to) {
  return [=](int i) {
    if (i < from || i >= to) return Eigen::Vector3f(0, -0.6f, 0);
    const float out = 0.5f * (1 + std::cos(2 * kPi * (i - from) / period));
    return Eigen::Vector3f(side * share * (0.35f * out - 0.17f), -0.25f, -0.35f);
  };
}

TEST(WaveSwings, ASwingTheOtherHandGoesAlongWithIsNoWaveWhenThatIsTested) {
  WaveSwingParams p = Params();
  p.sweep_dominance = 3.0f;  // the horizontal arm wave across the chest counts
  p.sweep_min_height_m = -0.35f;
  const auto boxing = [&] {
    return Waves(p, Turning(1, 30, 30, 150), Turning(0.8f, 30, 30, 150), 200);
  };
  const auto clap = [&] {
    return Waves(p, ShortClap(1, 1, 24, 30, 150), ShortClap(-1, 0.4f, 24, 30, 150), 200);
  };
  EXPECT_EQ(p.other_hand_max, 0.0f) << "off unless chosen";
  EXPECT_TRUE(Recognised(boxing())) << "without the test the turning fists are a held-up wave";
  EXPECT_TRUE(Recognised(clap())) << "and the uneven clap a sweep (the other hand under half)";
  p.other_hand_max = 0.25f;
  EXPECT_FALSE(Recognised(boxing()));
  EXPECT_FALSE(Recognised(clap()));
  // The other hand at rest, or jittering by a few centimetres, changes nothing for a wave.
  EXPECT_TRUE(Recognised(Waves(p, BentElbow(0.15f, 30, 30, 150), Rest(), 200)));
  EXPECT_TRUE(Recognised(Waves(p, BentElbow(0.15f, 30, 30, 150), Turning(0.1f, 23, 0, 200), 200)));
  EXPECT_TRUE(Recognised(Waves(p, Sweep(40, 30, 200), Rest(), 250)));
  // Arcs are not tested so (both arms go up and over together in a two-handed wave), nor are
  // mirrored swings held up over the head.
  EXPECT_TRUE(Recognised(Waves(p, Arc(1, 50, 30, 230), Arc(-1, 50, 30, 230), 280)));
  p.mirror_min_height_m = 0.1f;
  EXPECT_TRUE(Recognised(
      Waves(p, CrossingOverTheHead(1, 40, 30, 230), CrossingOverTheHead(-1, 40, 30, 230), 280)));
}

// ---- on the recordings, with the shipped parameters ----

struct Hits {
  int hit = 0, total = 0;
};

// For each sequence of `dir` that `want` selects, whether a wave was detected (in the labelled
// wave or, for `negatives`, in the whole clip or stretch).
Hits WavesIn(const std::string& dir, const std::function<bool(const ingest::Sequence&)>& want) {
  gestures::GestureParams p;
  EXPECT_TRUE(gestures::ReadGestureParams(
                  std::string(DEIXIS_SOURCE_DIR) + "/profiles/gestures/people.yaml", &p)
                  .ok());
  ingest::Dataset ds;
  EXPECT_TRUE(ingest::LoadDataset(dir, &ds).ok());
  Hits h;
  for (const auto& s : ds.sequences) {
    if (!want(s)) continue;
    const eval::PreparedSequence ps = eval::Prepare(s);
    const auto det = eval::Detect(ps, p);
    ++h.total;
    h.hit += !det[0].empty();
  }
  return h;
}

bool Action(const ingest::Sequence& s, const char* a) { return s.name.rfind(a, 0) == 0; }

TEST(WaveSwingsOnRecordings, MsrActionWavesOfEveryStyleAndNotClapsOrThrows) {
  DEIXIS_REQUIRE_DATA(dir, "msr_action3d");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  const Hits high = WavesIn(dir, [](const auto& s) { return Action(s, "a01_"); });
  const Hits horizontal = WavesIn(dir, [](const auto& s) { return Action(s, "a02_"); });
  const Hits two = WavesIn(dir, [](const auto& s) { return Action(s, "a11_"); });
  const Hits clap = WavesIn(dir, [](const auto& s) { return Action(s, "a10_"); });
  const Hits drawn = WavesIn(dir, [](const auto& s) {
    return Action(s, "a07_") || Action(s, "a08_") || Action(s, "a09_");
  });
  const Hits catches = WavesIn(dir, [](const auto& s) { return Action(s, "a04_"); });
  const Hits throws =
      WavesIn(dir, [](const auto& s) { return Action(s, "a06_") || Action(s, "a20_"); });
  const Hits boxing = WavesIn(dir, [](const auto& s) { return Action(s, "a12_"); });
  ASSERT_EQ(high.total, 21);
  ASSERT_EQ(two.total, 21);
  // The shipped parameters reach 19 / 19 / 21 of 21 and fire on 0 claps, 1 throw, no drawn X,
  // tick or circle and no catch (docs/results.md; 2 throws, 6 drawings and 2 catches before the
  // retrace test); the floors leave a margin of about one clip so that a regression shows. The
  // horizontal arm wave (an outstretched arm sweeping at or below shoulder height) was found in
  // 4 of 21 in each frame's own body axes, before their median (features::BodyAxesMedian).
  EXPECT_GE(high.hit, 17) << "high arm wave (straight arm)";
  EXPECT_GE(horizontal.hit, 17) << "horizontal arm wave";
  EXPECT_GE(two.hit, 19) << "two hand wave";
  EXPECT_LE(clap.hit, 1) << "hand clap, of " << clap.total;
  EXPECT_LE(throws.hit, 2) << "high throw, pick up & throw, of " << throws.total;
  EXPECT_LE(drawn.hit, 1) << "draw x, draw tick, draw circle, of " << drawn.total;
  EXPECT_LE(catches.hit, 1) << "hand catch, of " << catches.total;
  // Side-boxing turns the body with both fists: one clip was a wave until the other hand's test
  // (other_hand_max, 2026-12-22).
  EXPECT_EQ(boxing.hit, 0) << "side-boxing, of " << boxing.total;
}

TEST(WaveSwingsOnRecordings, UtKinectTwoHandedWavesAndNotItsClapsOrThrows) {
  DEIXIS_REQUIRE_DATA(dir, "utkinect_action3d");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  gestures::GestureParams p;
  ASSERT_TRUE(gestures::ReadGestureParams(
                  std::string(DEIXIS_SOURCE_DIR) + "/profiles/gestures/people.yaml", &p)
                  .ok());
  ingest::Dataset ds;
  ASSERT_TRUE(ingest::LoadDataset(dir, &ds).ok());
  ASSERT_EQ(ds.sequences.size(), 14u);
  int found = 0, false_alarms = 0, other = 0;
  for (const auto& s : ds.sequences) {
    ASSERT_EQ(s.labels.size(), 1u);
    ASSERT_EQ(s.other_activity.size() + (s.name == "s10_e02" ? 1u : 0u), 9u)
        << s.name;  // s10_e02: carry NaN
    const eval::PreparedSequence ps = eval::Prepare(s);
    const auto det = eval::Detect(ps, p);
    found += eval::CountsFor(ps, 0, det[0], 0.4).tp;
    const auto fa = eval::FalseAlarms(ps, det);
    false_alarms += fa[0];
    other += static_cast<int>(s.other_activity.size());
  }
  // The shipped parameters find 13 of 14 (at overlap 0.4; 11 before a wave went on at the
  // waver's slower pace, continue_factor: it was cut after its first two or three swings) and
  // fire during none of the others.
  EXPECT_GE(found, 12) << "of 14 waveHands";
  EXPECT_LE(false_alarms, 2) << "waves among " << other << " other actions";
}

TEST(WaveSwingsOnRecordings, HupbaBentElbowWaves) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  DEIXIS_REQUIRE_DATA(extras, "hr2i_extras");
  gestures::GestureParams p;
  ASSERT_TRUE(gestures::ReadGestureParams(
                  std::string(DEIXIS_SOURCE_DIR) + "/profiles/gestures/people.yaml", &p)
                  .ok());
  p.wave.method = "swings";  // the swing recogniser alone, whatever the profile combines it with
  ingest::Dataset ds;
  ASSERT_TRUE(ingest::LoadDataset(dir, &ds).ok());
  int tp = 0, labelled = 0;
  for (const auto& s : ds.sequences) {
    const eval::PreparedSequence ps = eval::Prepare(s);
    tp += eval::CountsFor(ps, 0, eval::Detect(ps, p)[0], 0.4).tp;
    labelled += static_cast<int>(ps.truth[0].size());
  }
  ASSERT_EQ(labelled, 20);
  EXPECT_GE(tp, 18);  // 20 of 20 with the shipped parameters
  // Announced within two swings or so: HuPBA waves at about 1 Hz; the median is 1.17 s after
  // the labelled start with the shipped parameters.
  const eval::EvalReport r =
      eval::Score(std::vector<eval::PreparedSequence>(),
                  [&](const std::string&) -> const gestures::GestureParams& { return p; });
  EXPECT_TRUE(r.announced.empty());  // nothing scored, nothing announced
  std::vector<eval::PreparedSequence> seqs;
  for (const auto& s : ds.sequences) seqs.push_back(eval::Prepare(s));
  const eval::EvalReport all =
      eval::Score(seqs, [&](const std::string&) -> const gestures::GestureParams& { return p; });
  const auto by = eval::ByDataset(all);
  ASSERT_FALSE(by.empty());
  EXPECT_GE(by[0].announced_n[0], 18);
  EXPECT_GT(by[0].announced_median_s[0], 0.3);  // not before a swing could have happened
  EXPECT_LT(by[0].announced_median_s[0], 1.6);
}

}  // namespace
}  // namespace deixis
