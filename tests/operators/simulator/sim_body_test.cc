// The simulated person is recognised like a real one: its gestures, fed through the same features
// and recognisers with the parameters trained on the real recordings (never tuned on simulation),
// are found where the screenplay put them; and pointing lands near the object pointed at.
#include "operators/simulator/sim_body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "deploy/evaluation/gesture_stats.h"
#include "operators/gestures/features.h"
#include "operators/gestures/gesture_bank.h"
#include "operators/gestures/point_detector.h"
#include "operators/pointing_estimator/pointing.h"
#include "tests/operators/data_dir.h"

namespace deixis::sim {
namespace {

struct Found {
  std::vector<gestures::Detection> dynamic;
  std::vector<gestures::PointDetector::Event> points;
  std::vector<Eigen::Vector3f> targets;
};

Found Recognise(BodySim& body, double seconds, const gestures::GestureParams& p) {
  gestures::DtwBank bank(p);
  gestures::PointDetector pd(p.point);
  features::FaceFeatureSampler face(p.face.every_f, p.face.threshold_deg);
  pointing::ArmAverager right(10);
  Found f;
  const seg::Plane floor{{0, 1, 0}, 0.7f};
  for (int i = 0; i < static_cast<int>(seconds * 30); ++i) {
    const ingest::BodySample b = body.At(i / 30.0);
    gestures::FrameInput in;
    in.index = i;
    for (auto [side, dst] : {std::pair{features::Side::kLeft, &in.left},
                             std::pair{features::Side::kRight, &in.right}}) {
      const auto a = features::ComputeArm(b.skeleton, side, {});
      *dst = {a.valid, a.neck_hand, a.elbow_angle, a.hip_hand, a.hand, a.elbow, a.shoulder};
    }
    const auto fs = face.Push(b.face);
    in.face_valid = fs.valid;
    in.pitch = fs.pitch;
    in.roll = fs.roll;
    in.yaw = fs.yaw;
    in.face = b.face;
    gestures::HeadAngles(b.skeleton, &in.head_valid, &in.head_pitch, &in.head_tilt);
    const features::BodyAxes ax = features::ComputeBodyAxes(b.skeleton);
    in.body_valid = ax.valid;
    in.up = ax.up;
    in.lateral = ax.lateral;
    if (in.right.valid) right.Push(in.right.elbow, in.right.hand);
    bank.Push(in, &f.dynamic);
    const size_t before = f.points.size();
    pd.Push(in, &f.points);
    for (size_t k = before; k < f.points.size(); ++k)
      if (f.points[k].type == gestures::PointDetector::Event::Type::kRecognized)
        f.targets.push_back(pointing::Intersect(right.elbow(), right.hand(), floor, 0.10f).point);
  }
  bank.Flush(&f.dynamic);
  return f;
}

gestures::GestureParams Shipped() {
  gestures::GestureParams p;
  Status st = gestures::ReadGestureParams(
      std::string(DEIXIS_SOURCE_DIR) + "/profiles/gestures/people.yaml", &p);
  EXPECT_TRUE(st.ok()) << st.message();
  return p;
}

// The simulated population as committed (profiles/scenarios/population.yaml).
void ReadCommittedPopulation(Population* pop) {
  const Status st =
      ReadPopulation(std::string(DEIXIS_SOURCE_DIR) + "/profiles/scenarios/population.yaml", pop);
  ASSERT_TRUE(st.ok()) << st.message();
}

// A person whose joints the simulator draws exactly: no noise, no dropouts, never lost.
Person Quiet() {
  Person p;
  p.joint_noise_m = 0;
  p.dropout_probability = 0;
  p.body_losses_per_min = 0;
  return p;
}

// The paper's screenplay for one user: wave, point at an object, nod, shake.
TEST(SimBody, ItsGesturesAreRecognisedWithTheParametersTrainedOnRealPeople) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");  // the reference models
  const gestures::GestureParams p = Shipped();
  // The paper's set-up: the object about 3 m from the sensor, the user 1.5 m to its side.
  const Eigen::Vector3f object(0.1f, -0.7f, 3.1f);
  Person person;
  person.feet = {-1.3f, -0.7f, 2.3f};
  person.aim_elevation_deg = 2.0f;
  BodySim body(person,
               {{Action::kWave, 1.0},
                {Action::kPoint, 5.0, 0, Side::kRight, object},
                {Action::kNod, 10.0},
                {Action::kShake, 15.0}},
               42);
  Found f = Recognise(body, 20.0, p);
  auto found = [&](gestures::Kind k, double from_s, double to_s) {
    for (const auto& d : f.dynamic)
      if (d.kind == k && !d.continuation && d.end >= from_s * 30 && d.begin <= to_s * 30)
        return true;
    return false;
  };
  EXPECT_TRUE(found(gestures::Kind::kWave, 1.0, 3.2));
  EXPECT_TRUE(found(gestures::Kind::kNod, 10.0, 13.1));
  EXPECT_TRUE(found(gestures::Kind::kNegate, 15.0, 18.0));
  EXPECT_FALSE(found(gestures::Kind::kWave, 4.0, 20.0));  // nothing else is a wave
  ASSERT_EQ(f.targets.size(), 1u);
  // The aiming error (2°), the overshoot (0.10 m) and the backward correction (0.10 m) move it a
  // little: within 0.35 m.
  const Eigen::Vector3f d = f.targets[0] - object;
  EXPECT_LT(std::hypot(d.x(), d.z()), 0.35f) << f.targets[0].transpose();
}

// Every wave style the population has (population.yaml) is a wave to the shipped recognisers.
TEST(SimBody, StraightArmAndTwoHandedWavesAreWaves) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");
  const gestures::GestureParams p = Shipped();
  Population pop;
  ASSERT_NO_FATAL_FAILURE(ReadCommittedPopulation(&pop));
  for (WaveStyle style : {WaveStyle::kBentElbow, WaveStyle::kStraightArm, WaveStyle::kTwoHanded})
    for (bool outward_first : {true, false}) {
      Defaults d;
      d.wave_style = style;
      d.wave_outward_first = outward_first;
      d.wave_s = 3.0;
      d.wave_hz = 0.8;
      // The population's mean person: half the measured mean peak-to-peak swings, about the
      // measured centre.
      d.wave_swing_rad =
          (style == WaveStyle::kBentElbow ? pop.bent_swing_rad.mean : pop.straight_swing_rad.mean) /
          2;
      d.wave_centre_rad = pop.straight_centre_rad.mean;
      Person person;
      person.feet = {-1.3f, -0.7f, 2.3f};
      BodySim body(person, {{Action::kWave, 1.0}}, 42, d);
      const Found f = Recognise(body, 6.0, p);
      int waves = 0;
      for (const auto& det : f.dynamic)
        waves += det.kind == gestures::Kind::kWave && !det.continuation;
      EXPECT_EQ(waves, 1) << WaveStyleName(style) << (outward_first ? " out first" : " in first");
    }
}

// The raised hand arrives at one end of its swing, not in its middle, as people's does: the first
// frame with the hand raised lies in the outer or inner third of the raised frames' sideways
// range in 46 of the 52 labelled waves of HuPBA, the TestSequences and UTKinect. Until
// 2026-12-22 the simulated swing started in the middle (a sine), and a brief wave's first swing
// was half of one.
TEST(SimBody, TheRaisedHandArrivesAtOneEndOfItsSwing) {
  Person quiet = Quiet();
  quiet.feet = {0, -0.7f, 2.3f};
  for (WaveStyle style : {WaveStyle::kBentElbow, WaveStyle::kStraightArm, WaveStyle::kTwoHanded})
    for (bool outward_first : {true, false}) {
      Defaults d;
      d.wave_style = style;
      d.wave_outward_first = outward_first;
      d.wave_hand_m = 0.5;
      d.wave_rise = 0.35;
      BodySim body(quiet, {{Action::kWave, 0.5}}, 3, d);
      std::vector<double> raised;
      for (int i = 0; i < 150; ++i) {
        const auto& a = body.At(i / 30.0).skeleton;
        if (a.joint[kinect::kHandRight].y() > a.joint[kinect::kShoulderRight].y() - 0.15f)
          raised.push_back(a.joint[kinect::kHandRight].x() - a.joint[kinect::kShoulderRight].x());
      }
      ASSERT_GT(raised.size(), 20u) << WaveStyleName(style);
      const auto [lo, hi] = std::minmax_element(raised.begin(), raised.end());
      ASSERT_GT(*hi - *lo, 0.2) << WaveStyleName(style);
      const double at = (raised.front() - *lo) / (*hi - *lo);
      EXPECT_TRUE(at < 1.0 / 3 || at > 2.0 / 3)
          << WaveStyleName(style) << (outward_first ? " out" : " in") << " first: arrives at " << at
          << " of its range";
    }
}

// A left-arm wave is the mirror image of the same person's right-arm wave: the hand's offset out
// from its shoulder is the same at every moment, whichever way the person swings first (the
// simulator once started every left-arm wave inwards and every right-arm one outwards).
TEST(SimBody, ALeftArmWaveMirrorsTheRightArmOne) {
  Person quiet = Quiet();
  quiet.feet = {0, -0.7f, 2.3f};
  for (WaveStyle style : {WaveStyle::kBentElbow, WaveStyle::kStraightArm})
    for (bool outward_first : {true, false}) {
      Defaults d;
      d.wave_style = style;
      d.wave_outward_first = outward_first;
      d.wave_hand_m = 0.5;
      Gesture left{Action::kWave, 0.5};
      left.arm = Side::kLeft;
      BodySim r(quiet, {{Action::kWave, 0.5}}, 3, d), l(quiet, {left}, 3, d);
      std::vector<double> raised;  // the right hand's offset out, while raised
      for (int i = 0; i < 90; ++i) {
        const auto& a = r.At(i / 30.0).skeleton;
        const auto& b = l.At(i / 30.0).skeleton;
        const Eigen::Vector3f lat =
            (a.joint[kinect::kShoulderRight] - a.joint[kinect::kShoulderLeft]).normalized();
        const float out_r =
            (a.joint[kinect::kHandRight] - a.joint[kinect::kShoulderRight]).dot(lat);
        const float out_l = -(b.joint[kinect::kHandLeft] - b.joint[kinect::kShoulderLeft]).dot(lat);
        EXPECT_NEAR(out_r, out_l, 2e-3f) << "frame " << i << " " << WaveStyleName(style);
        if (a.joint[kinect::kHandRight].y() > a.joint[kinect::kShoulderRight].y() - 0.15f)
          raised.push_back(out_r);
      }
      // Which end of its swing the raised hand reaches first, as gesture-stats measures it on
      // the recordings (outward_first_share).
      const double first = eval::OutwardFirst(raised);
      ASSERT_TRUE(std::isfinite(first)) << WaveStyleName(style);
      // A straight arm is raised through the side, so its hand comes from the outer end whichever
      // way it then swings (the recordings' whole-arm waves: 0.84 outward first).
      if (style == WaveStyle::kBentElbow)
        EXPECT_EQ(first, outward_first ? 1.0 : 0.0) << "the first end the raised hand reaches";
      else
        EXPECT_EQ(first, 1.0) << "a straight arm raised through the side";
    }
}

// The simulated people wave as many half swings as the recorded ones, counted as gesture-stats
// counts them (HalfSwings over the labelled stretch, the swinging as HuPBA labels it: after the
// arm is raised, before it is lowered): the count is what the simulator draws, and the duration
// follows from it and the frequency.
TEST(SimBody, ItsWavesHaveTheRecordingsNumberOfHalfSwings) {
  Population pop;
  ASSERT_NO_FATAL_FAILURE(ReadCommittedPopulation(&pop));
  std::mt19937_64 rng(11);
  Person quiet = Quiet();
  double drawn = 0, counted = 0, off = 0;
  int short_waves = 0;
  std::vector<double> counts, rates;
  constexpr int kPeople = 60;
  for (int i = 0; i < kPeople; ++i) {
    const Defaults d = DrawStyle(rng, pop);
    BodySim body(quiet, {{Action::kWave, 1.0}}, 100 + i, d);
    const Gesture& g = body.gestures()[0];
    std::vector<double> lateral;
    const double swinging = g.duration_s - 2 * kWaveRaiseS;
    ASSERT_GT(swinging, 0);
    for (int k = static_cast<int>(std::ceil((1.0 + kWaveRaiseS) * 30));
         k <= static_cast<int>((1.0 + kWaveRaiseS + swinging) * 30); ++k) {
      const auto& s = body.At(k / 30.0).skeleton;
      lateral.push_back(s.joint[kinect::kHandRight].x() - s.joint[kinect::kShoulderRight].x());
    }
    const double n = eval::HalfSwings(lateral), want = 2 * g.frequency_hz * swinging;
    ASSERT_TRUE(std::isfinite(n));
    drawn += want;
    counted += n;
    off += std::fabs(n - want);
    short_waves += n < 3;
    counts.push_back(n);
    rates.push_back(g.frequency_hz);
  }
  // The count does not grow with the speed: r = 0.11 over the recordings' waves. Drawing the
  // duration and the frequency apart gave r = 0.6 here (slow waves short, fast ones long).
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return m / static_cast<double>(v.size());
  };
  const double mc = mean(counts), mr = mean(rates);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    sxy += (counts[i] - mc) * (rates[i] - mr);
    sxx += (counts[i] - mc) * (counts[i] - mc);
    syy += (rates[i] - mr) * (rates[i] - mr);
  }
  const double r = sxy / std::sqrt(sxx * syy);
  EXPECT_LT(std::fabs(r), 0.35) << "correlation of the half swings with the frequency";
  drawn /= kPeople;
  counted /= kPeople;
  // Each wave within about one half swing of what was drawn (the raise and the lowering add or
  // take one at the ends), and the people's mean that of the recordings.
  EXPECT_LT(off / kPeople, 1.0);
  EXPECT_NEAR(counted, drawn, 0.6);
  EXPECT_NEAR(counted, pop.wave_half_swings.mean, 0.8);
  // Brief waves of one back-and-forth are as rare as in the recordings (8 of 115 there).
  EXPECT_LE(short_waves, kPeople / 5);
  printf(
      "half swings: drawn %.2f, counted %.2f, mean |counted - drawn| %.2f, under 3: %d of %d, "
      "r with the frequency %.2f\n",
      drawn, counted, off / kPeople, short_waves, kPeople, r);
}

// Nods and shakes likewise: as many half swings as the recorded ones, counted as gesture-stats
// counts them (the head joint's pitch about the neck for a nod, the face's yaw for a shake), and
// no single down-and-up nod where no recording has one (every recorded nod has at least 3 half
// swings; drawing the duration and the frequency apart gave fewer in 9 nods of 60).
TEST(SimBody, ItsNodsAndShakesHaveTheRecordingsNumberOfHalfSwings) {
  Population pop;
  ASSERT_NO_FATAL_FAILURE(ReadCommittedPopulation(&pop));
  std::mt19937_64 rng(12);
  Person quiet = Quiet();
  constexpr int kPeople = 60;
  for (Action a : {Action::kNod, Action::kShake}) {
    double drawn = 0, counted = 0;
    int under3 = 0;
    for (int i = 0; i < kPeople; ++i) {
      const Defaults d = DrawStyle(rng, pop);
      BodySim body(quiet, {{a, 1.0}}, 300 + i, d);
      const Gesture& g = body.gestures()[0];
      std::vector<double> angle;
      for (int k = 30; k <= 30 + static_cast<int>(g.duration_s * 30); ++k) {
        const ingest::BodySample b = body.At(k / 30.0);
        if (a == Action::kShake) {
          ASSERT_TRUE(b.face.tracked);
          angle.push_back(b.face.yaw);
        } else {
          bool valid = false;
          float pitch = 0, tilt = 0;
          gestures::HeadAngles(b.skeleton, &valid, &pitch, &tilt);
          ASSERT_TRUE(valid);
          angle.push_back(pitch);
        }
      }
      const double n = eval::HalfSwings(angle);
      ASSERT_TRUE(std::isfinite(n));
      // The count drawn (sim_body.cc: a shake starts and ends in the middle, one crossing less).
      drawn += 2 * g.frequency_hz * g.duration_s - (a == Action::kShake ? 1 : 0);
      counted += n;
      under3 += n < 3;
    }
    const Population::Spread& rec = a == Action::kNod ? pop.nod_half_swings : pop.shake_half_swings;
    const char* what = a == Action::kNod ? "nods" : "shakes";
    EXPECT_NEAR(counted / kPeople, drawn / kPeople, 0.6) << what;
    EXPECT_NEAR(counted / kPeople, rec.mean, 0.8) << what;
    EXPECT_LE(under3, kPeople / 15) << what << " of a single down and up (or side and back)";
    printf("%s: half swings drawn %.2f, counted %.2f (recordings %.2f), under 3: %d of %d\n", what,
           drawn / kPeople, counted / kPeople, rec.mean, under3, kPeople);
  }
}

TEST(SimBody, TheSameSeedGivesTheSameFrames) {
  BodySim a(Person{}, {{Action::kWave, 0.5}}, 7), b(Person{}, {{Action::kWave, 0.5}}, 7),
      c(Person{}, {{Action::kWave, 0.5}}, 8);
  bool differ = false;
  for (int i = 0; i < 60; ++i) {
    const auto x = a.At(i / 30.0), y = b.At(i / 30.0), z = c.At(i / 30.0);
    for (int k = 0; k < kinect::kJointCount; ++k) {
      EXPECT_EQ(x.skeleton.joint[k], y.skeleton.joint[k]);
      differ |= x.skeleton.joint[k] != z.skeleton.joint[k];
    }
  }
  EXPECT_TRUE(differ);
}

// The simulated wave has the measured shape: hand swinging about 0.5 m sideways, elbow ~1.7 rad.
TEST(SimBody, ASimulatedWaveLooksLikeTheMeasuredOnes) {
  Person quiet;
  quiet.joint_noise_m = 0;
  quiet.dropout_probability = 0;
  BodySim body(quiet, {{Action::kWave, 0.0, 3.0}}, 1);
  float lo = 1e9, hi = -1e9, angle_sum = 0;
  int n = 0;
  for (int i = 15; i < 75; ++i) {
    const auto s = body.At(i / 30.0).skeleton;
    const auto a = features::ComputeArm(s, features::Side::kRight, {});
    lo = std::min(lo, a.hand.x() - s.joint[kinect::kShoulderRight].x());
    hi = std::max(hi, a.hand.x() - s.joint[kinect::kShoulderRight].x());
    angle_sum += a.elbow_angle;
    ++n;
  }
  EXPECT_NEAR(hi - lo, 0.51f, 0.15f);
  EXPECT_NEAR(angle_sum / n, 1.70f, 0.25f);
}

// A bent-elbow wave takes the hand the person's own distance sideways (Defaults::wave_hand_m, drawn
// from the recordings' bent_hand_m): the upper arm rocks with the forearm, the elbow's swing stays
// what it was; without it, the forearm alone turns about a still elbow.
TEST(SimBody, ABentElbowWaveTakesTheHandThePersonsOwnDistance) {
  auto travel = [](double hand_m, float* elbow_p2p) {
    Person quiet;
    quiet.joint_noise_m = 0;
    quiet.dropout_probability = 0;
    Defaults d;
    d.wave_swing_rad = 0.6;
    d.wave_hz = 1.0;
    d.wave_hand_m = hand_m;
    BodySim body(quiet, {{Action::kWave, 0.0, 3.0}}, 1, d);
    float lo = 1e9, hi = -1e9, elo = 1e9, ehi = -1e9;
    for (int i = 15; i < 75; ++i) {  // past the raise, before the lowering
      const auto s = body.At(i / 30.0).skeleton;
      const auto a = features::ComputeArm(s, features::Side::kRight, {});
      lo = std::min(lo, a.hand.x() - s.joint[kinect::kShoulderRight].x());
      hi = std::max(hi, a.hand.x() - s.joint[kinect::kShoulderRight].x());
      elo = std::min(elo, a.elbow_angle);
      ehi = std::max(ehi, a.elbow_angle);
    }
    *elbow_p2p = ehi - elo;
    return hi - lo;
  };
  float elbow_still = 0, elbow_rocked = 0, elbow_far = 0;
  const float still = travel(0, &elbow_still);
  EXPECT_LT(still, 0.5f);
  EXPECT_NEAR(travel(0.6, &elbow_rocked), 0.6f, 0.04f);
  EXPECT_NEAR(travel(0.75, &elbow_far), 0.75f, 0.05f);
  EXPECT_NEAR(elbow_rocked, elbow_still, 0.05f);
  // Asked for less than the forearm alone gives: the forearm alone.
  float e = 0;
  EXPECT_NEAR(travel(0.2, &e), still, 1e-4f);
}

// gesture-stats' per-swing figures on a known swing: x = 0.3 sin, three periods with a slow drift
// of 0.2 m (peak to peak counts it: 0.8; a swing only its share, 0.033); h = 0.1 sin^2, highest at
// the ends of each swing: it ranges 0.1 over every swing of 0.6.
TEST(GestureStats, ASwingsTravelAndRiseAreMeasuredExtremeToExtreme) {
  std::vector<double> x, h;
  for (int i = 0; i <= 270; ++i) {
    const double ph = 2 * M_PI * i / 90;
    x.push_back(0.3 * std::sin(ph) + 0.2 * i / 270);
    h.push_back(0.1 * std::sin(ph) * std::sin(ph));
  }
  EXPECT_NEAR(eval::SwingTravel(x), 0.6, 0.04);  // each swing 0.6 +- the drift of 0.033
  EXPECT_NEAR(eval::SwingRise(x, h), 0.1 / 0.6, 0.02);
  EXPECT_TRUE(std::isnan(eval::SwingTravel({0, 1, 2})));
  EXPECT_TRUE(std::isnan(eval::SwingRise(x, {0.1, 0.2})));  // not matching
}

// With the person's rise (Defaults::wave_rise, drawn from the recordings' bent_rise_per_travel),
// a bent-elbow wave takes the hand their distance sideways and up and down by their share of it,
// measured as gesture-stats measures the recordings (SwingTravel, SwingRise over the frames the
// hand is raised). Without it, the rock alone took the widest wavers' hands as far up and down
// as sideways (0.9-1.1 times at 0.7-0.9 m), where the recordings' people do a third of that.
TEST(SimBody, ABentElbowWaveRisesAndFallsByThePersonsShareOfItsTravel) {
  auto measure = [](double hand_m, double rise, double* travel, double* up,
                    double elbow_swing = 0.3) {
    Person quiet;
    quiet.joint_noise_m = 0;
    quiet.dropout_probability = 0;
    Defaults d;
    d.wave_hz = 1.0;
    d.wave_swing_rad = elbow_swing;  // the forearm alone at 0.3: 0.18 m
    d.wave_hand_m = hand_m;
    d.wave_rise = rise;
    BodySim body(quiet, {{Action::kWave, 0.0, 4.0}}, 1, d);
    std::vector<double> x, h;
    for (int i = 0; i < 120; ++i) {
      const auto s = body.At(i / 30.0).skeleton;
      const auto a = features::ComputeArm(s, features::Side::kRight, {});
      if (a.hand.y() > a.shoulder.y() - 0.15f) {
        x.push_back(a.hand.x() - a.shoulder.x());
        h.push_back(a.hand.y() - a.shoulder.y());
      }
    }
    *travel = eval::SwingTravel(x);
    *up = eval::SwingRise(x, h);
  };
  // What a 1.72 m person's arm can do: both as asked.
  for (auto [hand_m, rise] :
       {std::pair{0.35, 0.2}, {0.35, 0.35}, {0.35, 0.5}, {0.5, 0.35}, {0.5, 0.5}, {0.6, 0.45}}) {
    double travel = 0, up = 0;
    measure(hand_m, rise, &travel, &up);
    EXPECT_NEAR(travel, hand_m, 0.05) << hand_m << " m, rise " << rise;
    EXPECT_NEAR(up, rise, 0.06) << hand_m << " m, rise " << rise;
  }
  // Further than it goes, or less rise than such a travel takes: near both, nothing like the
  // rock's rise.
  for (auto [hand_m, rise] : {std::pair{0.5, 0.2}, {0.75, 0.35}, {0.9, 0.35}}) {
    double travel = 0, up = 0;
    measure(hand_m, rise, &travel, &up);
    EXPECT_NEAR(travel, std::min(hand_m, 0.69), 0.12) << hand_m << " m, rise " << rise;
    EXPECT_NEAR(up, rise, 0.15) << hand_m << " m, rise " << rise;
  }
  // Without a rise, the rock alone: wide waves go up and down nearly as far as sideways (0.69
  // since the swing starts at one end; 0.7-1.1 before), twice what the recordings' people do.
  double travel = 0, up = 0;
  measure(0.75, 0, &travel, &up, 0.7);
  EXPECT_GT(up, 0.6);
  // Less than the forearm alone gives at the person's elbow swing (0.7 rad: 0.41 m): that.
  measure(0.2, 0.35, &travel, &up, 0.7);
  EXPECT_NEAR(travel, 0.41, 0.05);
  EXPECT_NEAR(up, 0.35, 0.08);
}

// A simulated point holds the person's own hand-to-hip distance (the elbow swivels about the
// pointing ray), and the forearm still aims at the object whatever that distance.
TEST(SimBody, APointHoldsThePersonsHandToHipDistance) {
  const Eigen::Vector3f object(0.1f, -0.7f, 3.1f);
  Person person;
  person.feet = {-1.3f, -0.7f, 2.3f};
  person.joint_noise_m = 0;
  person.dropout_probability = 0;
  person.overshoot_m = 0;
  person.aim_elevation_deg = person.aim_azimuth_deg = 0;
  float reached[2] = {0, 0};
  int k = 0;
  for (float wanted : {0.42f, 0.55f}) {
    Defaults style;
    style.point_hand_hip_m = wanted;
    style.point_elbow_rad = 2.5f;  // bent enough for the hand to come near the hip
    style.point_hold_s = 2.0;
    BodySim body(person, {{Action::kPoint, 0.0, 0, Side::kRight, object}}, 3, style);
    const auto s = body.At(1.2).skeleton;  // in the hold: 0.5 s raise, 2 s still
    const auto a = features::ComputeArm(s, features::Side::kRight, {});
    reached[k++] = a.hip_hand;
    EXPECT_NEAR(a.hip_hand, wanted, 0.03f) << "wanted " << wanted;
    const auto hit = pointing::Intersect(a.elbow, a.hand, {{0, 1, 0}, 0.7f}, 0.0f).point;
    EXPECT_LT(std::hypot(hit.x() - object.x(), hit.z() - object.z()), 0.05f) << hit.transpose();
  }
  EXPECT_GT(reached[1] - reached[0], 0.1f);
}

// The simulated people point as the recorded ones do: drawn from the committed population and
// pointing at one of the nearest objects of the generated scenes, few hold the arm nearer the
// trunk than any of the 47 recorded points does (the shoulder-to-hand line 32 degrees from the
// downward vertical at the middle of the hold, TestSequence 3's steep points; the others 35-98).
// Until 2026-12-19 gesture-stats measured some points on the hanging arm, and the people drawn
// from it wanted their hand nearer the hip, which the simulator reached by letting the arm hang.
TEST(SimBody, ThePopulationHoldsThePointingArmOutAsPeopleDo) {
  Population pop;
  ASSERT_NO_FATAL_FAILURE(ReadCommittedPopulation(&pop));
  std::mt19937_64 rng(7);
  Person person;
  person.feet = {-1.3f, -0.7f, 2.3f};
  person.joint_noise_m = 0;
  person.dropout_probability = 0;
  const Eigen::Vector3f object(-0.2f, -0.7f, 2.8f);  // 1.2 m away
  const int n = 200;
  int hanging = 0;
  for (int i = 0; i < n; ++i) {
    Defaults style = DrawStyle(rng, pop);
    style.point_hold_s = 2.0;
    BodySim body(person, {{Action::kPoint, 0.0, 0, Side::kRight, object}}, i, style);
    const auto sk = body.At(1.2).skeleton;  // in the hold: 0.5 s raise, 2 s still
    const Eigen::Vector3f arm =
        sk.joint[kinect::Joint::kHandRight] - sk.joint[kinect::Joint::kShoulderRight];
    const float from_down =
        std::acos(std::clamp(-arm.normalized().y(), -1.0f, 1.0f)) * 180 / 3.14159265f;
    hanging += from_down < 32;
  }
  EXPECT_LE(hanging, n / 20) << hanging << " of " << n
                             << " simulated points hold the arm under 32 degrees from the trunk";
}

}  // namespace
}  // namespace deixis::sim
