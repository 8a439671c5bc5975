#include "operators/simulator/sim_body.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

namespace deixis::sim {

using kinect::Joint;

namespace {
constexpr double kPi = M_PI;
float Smooth(double x) {
  return static_cast<float>(x <= 0 ? 0 : x >= 1 ? 1 : 0.5 - 0.5 * std::cos(kPi * x));
}
}  // namespace

const char* WaveStyleName(WaveStyle w) {
  switch (w) {
    case WaveStyle::kBentElbow:
      return "bent_elbow";
    case WaveStyle::kStraightArm:
      return "straight_arm";
    case WaveStyle::kTwoHanded:
      return "two_handed";
  }
  return "?";
}

// The clip limits are what people can do, not measurements: a draw outside them is put back in.
Defaults DrawStyle(std::mt19937_64& rng, const Population& pop) {
  auto draw = [&](const Population::Spread& sp, double lo, double hi) {
    return std::clamp(std::normal_distribution<double>(sp.mean, sp.sd)(rng), lo, hi);
  };
  Defaults d;
  d.wave_hz = draw(pop.wave_hz, 0.5, 2.0);
  // How many half swings, and from them and the frequency the duration: over the recordings' 115
  // waves the count and the frequency are nearly independent (r = 0.11) and the duration is not
  // (r = -0.68 with the frequency). Drawing the duration and the frequency apart, as before
  // 2026-12-18, made slow waves short (a 2.8 s wave at 0.5 Hz has 2-3 half swings): 10 % of the
  // simulated waves had fewer than 3 half swings, 7 % of the recorded ones do, 6 % now. The count
  // is at least one back-and-forth (two half swings: the fewest any recorded wave has); the
  // simulator's waves have 2 * wave_hz * wave_s half swings by gesture-stats' own count
  // (sim_body_test).
  d.wave_s = draw(pop.wave_half_swings, 2.0, 10.0) / (2 * d.wave_hz);
  const double u = std::uniform_real_distribution<double>(0, 1)(rng);
  d.wave_style = u < pop.two_handed_share                            ? WaveStyle::kTwoHanded
                 : u < pop.two_handed_share + pop.straight_arm_share ? WaveStyle::kStraightArm
                                                                     : WaveStyle::kBentElbow;
  d.wave_swing_rad = d.wave_style == WaveStyle::kBentElbow
                         ? draw(pop.bent_swing_rad, 0.5, 2.2) / 2
                         : draw(pop.straight_swing_rad, 0.3, 2.4) / 2;
  d.wave_centre_rad = draw(pop.straight_centre_rad, -0.3, 1.4);
  // Nods and shakes as waves (since 2026-12-22): the count of half swings and the frequency
  // drawn, the duration derived. Drawn apart, the duration and the frequency gave slow nods that
  // were short: under 3 half swings, a single down and up, in 9 of 60 simulated nods, while
  // every recorded nod has at least 3 (4.2 +- 0.6 across HuPBA's users; shakes 6.3 +- 1.2, at
  // least 3). The same two draws as before, in the other order, so that every later draw gives
  // what it gave.
  d.nod_hz = draw(pop.nod_hz, 0.4, 1.5);
  d.nod_s = draw(pop.nod_half_swings, 2.0, 12.0) / (2 * d.nod_hz);
  d.nod_face_deg = draw(pop.nod_face_deg, 12.0, 60.0) / 2;
  d.shake_hz = draw(pop.shake_hz, 0.6, 1.8);
  // gesture-stats counts the times a signal crosses its middle: a nod (down and back, from rest
  // at one end) crosses it twice a cycle, a shake (from the middle out to one side) once less in
  // all, as a recorded one does; so a shake of N counted half swings lasts N + 1 of them.
  d.shake_s = (draw(pop.shake_half_swings, 2.0, 16.0) + 1) / (2 * d.shake_hz);
  d.shake_face_deg = draw(pop.shake_face_deg, 40.0, 100.0) / 2;
  d.point_hold_s = draw(pop.point_hold_s, 0.7, 3.0);
  d.point_elbow_rad = static_cast<float>(draw(pop.point_elbow_rad, 2.4, 3.1));
  d.point_hand_hip_m = static_cast<float>(draw(pop.point_hand_hip_m, 0.2, 0.8));
  // Drawn last, so that the draws before it give the people they gave before it existed.
  d.wave_hand_m = draw(pop.bent_hand_m, 0.2, 0.9);
  d.wave_outward_first = std::uniform_real_distribution<double>(0, 1)(rng) <
                         (d.wave_style == WaveStyle::kBentElbow ? pop.bent_outward_first_share
                                                                : pop.straight_outward_first_share);
  // From a stream of its own, so that every draw after it (here and in `deixis simulate`) gives
  // the people it gave before it existed.
  std::mt19937_64 peek = rng, own(peek() ^ 0x9E3779B97F4A7C15ull);
  d.wave_rise = std::clamp(
      std::normal_distribution<double>(pop.bent_rise.mean, pop.bent_rise.sd)(own), 0.1, 0.9);
  return d;
}

namespace {
const char* const kSpreads[] = {"wave_s",
                                "wave_hz",
                                "wave_half_swings",
                                "bent_swing_rad",
                                "straight_swing_rad",
                                "straight_centre_rad",
                                "nod_s",
                                "nod_hz",
                                "nod_face_deg",
                                "shake_s",
                                "shake_hz",
                                "shake_face_deg",
                                "point_hold_s",
                                "point_elbow_rad",
                                "point_hand_hip_m",
                                "bent_hand_m",
                                "bent_rise",
                                "nod_half_swings",
                                "shake_half_swings"};
Population::Spread* SpreadOf(Population& p, const std::string& k) {
  Population::Spread* all[] = {&p.wave_s,
                               &p.wave_hz,
                               &p.wave_half_swings,
                               &p.bent_swing_rad,
                               &p.straight_swing_rad,
                               &p.straight_centre_rad,
                               &p.nod_s,
                               &p.nod_hz,
                               &p.nod_face_deg,
                               &p.shake_s,
                               &p.shake_hz,
                               &p.shake_face_deg,
                               &p.point_hold_s,
                               &p.point_elbow_rad,
                               &p.point_hand_hip_m,
                               &p.bent_hand_m,
                               &p.bent_rise,
                               &p.nod_half_swings,
                               &p.shake_half_swings};
  for (size_t i = 0; i < std::size(kSpreads); ++i)
    if (k == kSpreads[i]) return all[i];
  return nullptr;
}
}  // namespace

Status ReadPopulation(const std::string& path, Population* out) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap())
      return DataLoss(fmt::format("{}: not a population file (a map of figures)", path));
    Population p;
    for (const char* k : kSpreads) {
      const YAML::Node n = root[k];
      if (!n || !n.IsMap() || !n["mean"] || !n["sd"])
        return DataLoss(fmt::format("{}: `{}: {{mean, sd}}` missing", path, k));
      Population::Spread* sp = SpreadOf(p, k);
      sp->mean = n["mean"].as<double>();
      sp->sd = n["sd"].as<double>();
      if (!std::isfinite(sp->mean) || !(sp->sd >= 0))
        return DataLoss(fmt::format("{}: `{}` needs a finite mean and sd >= 0", path, k));
    }
    for (const char* k : {"straight_arm_share", "two_handed_share", "bent_outward_first_share",
                          "straight_outward_first_share"})
      if (!root[k] || !root[k].IsScalar())
        return DataLoss(fmt::format("{}: `{}: SHARE` missing", path, k));
    p.straight_arm_share = root["straight_arm_share"].as<double>();
    p.two_handed_share = root["two_handed_share"].as<double>();
    p.bent_outward_first_share = root["bent_outward_first_share"].as<double>();
    p.straight_outward_first_share = root["straight_outward_first_share"].as<double>();
    for (double v : {p.bent_outward_first_share, p.straight_outward_first_share})
      if (!(v >= 0 && v <= 1))
        return DataLoss(fmt::format("{}: the outward-first shares must be in [0, 1]", path));
    if (!(p.straight_arm_share >= 0 && p.two_handed_share >= 0 &&
          p.straight_arm_share + p.two_handed_share <= 1))
      return DataLoss(
          fmt::format("{}: the wave style shares must be in [0, 1] and add up to at most 1", path));
    if (root["provenance"]) p.provenance = root["provenance"].as<std::string>();
    *out = p;
    return OkStatus();
  } catch (const YAML::BadFile&) {
    return NotFound(fmt::format("{}: cannot open the population file", path));
  } catch (const YAML::Exception& e) {
    return DataLoss(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
}

Status WritePopulation(const std::string& path, const Population& p) {
  Population check = p;
  for (const char* k : kSpreads)
    if (!std::isfinite(SpreadOf(check, k)->mean) || !std::isfinite(SpreadOf(check, k)->sd))
      return InvalidArgument(
          fmt::format("{}: the data measure no `{}` (give recordings with every gesture and "
                      "wave style: hr2i_hupba for the head and the point, utkinect_action3d or "
                      "msr_action3d for straight-arm waves)",
                      path, k));
  if (!std::isfinite(p.straight_arm_share) || !std::isfinite(p.two_handed_share) ||
      !std::isfinite(p.bent_outward_first_share) || !std::isfinite(p.straight_outward_first_share))
    return InvalidArgument(fmt::format("{}: the data measure no wave styles", path));
  std::ofstream f(path);
  f << "# The simulated users' population, written by `deixis gesture-stats --population`; a test\n"
       "# re-derives it from the recordings. Each figure: mean and sd across subjects.\n";
  f << "provenance: \"" << p.provenance << "\"\n";
  Population q = p;
  for (const char* k : kSpreads) {
    const Population::Spread* sp = SpreadOf(q, k);
    f << fmt::format("{}: {{mean: {:.4f}, sd: {:.4f}}}\n", k, sp->mean, sp->sd);
  }
  f << fmt::format("straight_arm_share: {:.4f}\ntwo_handed_share: {:.4f}\n", p.straight_arm_share,
                   p.two_handed_share);
  f << fmt::format("bent_outward_first_share: {:.4f}\nstraight_outward_first_share: {:.4f}\n",
                   p.bent_outward_first_share, p.straight_outward_first_share);
  if (!f) return Internal(fmt::format("{}: cannot write", path));
  return OkStatus();
}

namespace {
// The arm's segments as fractions of the stature (Drillis & Contini).
constexpr float kUpperArm = 0.186f, kForearm = 0.146f, kHand = 0.05f;

// A bent-elbow wave's upper arm and forearm directions (`out` +1 for the right arm, -1 for the
// left) at `swing` radians of the forearm from its centre, the whole arm turned about the forward
// axis by `rock` radians per radian of the forearm's swing, in the same direction.
void BentElbowArm(float out, float swing, float rock, Eigen::Vector3f* u, Eigen::Vector3f* f) {
  // Upper arm out to the side and a little forward; the forearm up, swinging sideways.
  const Eigen::AngleAxisf turn(-rock * swing, Eigen::Vector3f::UnitZ());
  const float phi = 0.1f * out + swing;
  *u = turn * Eigen::Vector3f(out, 0.05f, -0.25f).normalized();
  *f = turn * Eigen::Vector3f(std::sin(phi), std::cos(phi), -0.15f).normalized();
}

// How far a bent-elbow wave takes the hand sideways, peak to peak (the arm's segments `upper` and
// `reach` long, the forearm swinging ±`swing`, the arm rocked by `rock`).
float HandTravel(float upper, float reach, float swing, float rock) {
  Eigen::Vector3f u, f;
  BentElbowArm(1, swing, rock, &u, &f);
  const float right = (upper * u + reach * f).x();
  BentElbowArm(1, -swing, rock, &u, &f);
  return right - (upper * u + reach * f).x();
}

// The rock that takes the hand `hand_m` sideways, peak to peak, at a forearm swing of ±`swing`:
// the recordings' people rock the upper arm with the forearm (HuPBA's hands go 0.51 m sideways
// where a forearm turning about a still elbow by their elbow angle's swing goes about 0.43 m).
float RockFor(float upper, float reach, float swing, double hand_m) {
  if (!(hand_m > 0) || !(swing > 0.05f)) return 0;
  auto p2p = [&](float rock) { return HandTravel(upper, reach, swing, rock); };
  // The hand's travel grows with the rock while the whole arm turns by less than a right angle.
  float lo = 0, hi = std::max(0.0f, static_cast<float>(kPi / 2) / swing - 1);
  if (p2p(lo) >= hand_m) return 0;
  if (p2p(hi) <= hand_m) return hi;
  for (int i = 0; i < 30; ++i) {
    const float mid = 0.5f * (lo + hi);
    (p2p(mid) < hand_m ? lo : hi) = mid;
  }
  return 0.5f * (lo + hi);
}

// The forearm's swing and the rock (as RockFor's) that take the hand `hand_m` sideways over a
// swing while it rises and falls `rise` times that (Defaults::wave_rise). The rock alone cannot:
// it turns the whole arm about the shoulder, and the further it takes the hand sideways, the
// further the elbow goes up and down with it (RockFor's wavers at 0.7-0.9 m rose and fell 0.9-1.1
// times as far as they went sideways, where the recordings' bent-elbow waves do 0.33-0.36 times,
// median of each dataset's people, and the widest ones, UTKinect's 0.73 m, 0.36). A forearm
// turning further about the elbow rises and falls less per metre (the hand is lower at both
// ends by 1 - cos of the swing). Over a grid of forearm swings (0.1-1.5 rad) and rocks, the pair
// nearest both, 5 cm of travel weighing as 0.05 of rise per metre: not every pair can be had (a
// 1.72 m person's raised hand goes at most about 0.69 m sideways, and the further, the more it
// rises: at 0.5 m at least 0.28 times that), and then the person gets what their arm allows.
// Asked for less travel than the forearm alone gives at the person's elbow swing `elbow_swing`:
// that much, as RockFor does (no recorded bent-elbow wave goes less than 0.32 m sideways; the
// draws' normal spread reaches 0.2).
void FitBentWave(float upper, float reach, double hand_m, double rise, float elbow_swing,
                 double* swing, float* rock) {
  hand_m = std::max<double>(hand_m, HandTravel(upper, reach, elbow_swing, 0));
  auto measure = [&](float a, float r, float* travel, float* up) {
    float hlo = 1e9f, hhi = -1e9f;
    constexpr int kSteps = 24;
    for (int k = 0; k <= kSteps; ++k) {
      const float s = a * static_cast<float>(std::sin(-kPi / 2 + kPi * k / kSteps));
      Eigen::Vector3f u, f;
      BentElbowArm(1, s, r, &u, &f);
      const float h = (upper * u + reach * f).y();
      hlo = std::min(hlo, h);
      hhi = std::max(hhi, h);
    }
    *travel = HandTravel(upper, reach, a, r);
    *up = hhi - hlo;
  };
  double best = std::numeric_limits<double>::infinity();
  for (int i = 5; i <= 75; ++i) {
    const float a = i / 50.0f, top = std::max(0.0f, static_cast<float>(kPi / 2) / a - 1);
    for (int k = 0; k <= 60; ++k) {
      const float r = top * k / 60;
      float t = 0, h = 0;
      measure(a, r, &t, &h);
      if (!(t > 0.05f)) continue;
      const double cost = std::pow((t - hand_m) / 0.05, 2) + std::pow((h / t - rise) / 0.05, 2);
      if (cost < best) best = cost, *swing = a, *rock = r;
    }
  }
}
}  // namespace

BodySim::BodySim(const Person& p, std::vector<Gesture> screenplay, uint64_t seed, const Defaults& d)
    : p_(p), d_(d), rng_(seed), style_rng_(seed ^ 0x5DEECE66Dull) {
  const float H = p_.height_m;
  wave_swing_ = d_.wave_swing_rad;
  if (d_.wave_style == WaveStyle::kBentElbow && d_.wave_hand_m > 0 && d_.wave_rise > 0)
    FitBentWave(kUpperArm * H, (kForearm + kHand) * H, d_.wave_hand_m, d_.wave_rise,
                static_cast<float>(d_.wave_swing_rad), &wave_swing_, &rock_);
  else if (d_.wave_style == WaveStyle::kBentElbow)
    rock_ = RockFor(kUpperArm * H, (kForearm + kHand) * H, static_cast<float>(d_.wave_swing_rad),
                    d_.wave_hand_m);
  for (auto& n : noise_) n.setZero();  // Eigen does not initialise
  for (auto& n : truth_) n.setZero();
  for (auto& g : screenplay) play_.push_back(Instantiate(g));
}

// Fills what a gesture leaves open from the person's style, varied a little from one repetition
// to the next (people do not repeat themselves exactly).
Gesture BodySim::Instantiate(Gesture g) {
  std::normal_distribution<double> vary(1.0, d_.repeat_spread);
  auto around = [&](double v) { return v * std::clamp(vary(style_rng_), 0.7, 1.3); };
  switch (g.action) {
    case Action::kWave:
      // The person's number of swings, varied; at this repetition's speed it gives the duration.
      {
        const bool timed = g.duration_s > 0;
        const double cycles = timed ? 0 : around(d_.wave_s * d_.wave_hz);
        if (g.frequency_hz <= 0) g.frequency_hz = around(d_.wave_hz);
        if (!timed) g.duration_s = cycles / g.frequency_hz + 2 * kWaveRaiseS;
      }
      if (g.amplitude <= 0) g.amplitude = around(wave_swing_);
      break;
    case Action::kNod:
      if (g.duration_s <= 0) g.duration_s = around(d_.nod_s);
      if (g.frequency_hz <= 0) g.frequency_hz = around(d_.nod_hz);
      if (g.amplitude <= 0) g.amplitude = around(d_.nod_face_deg);
      break;
    case Action::kShake:
      if (g.duration_s <= 0) g.duration_s = around(d_.shake_s);
      if (g.frequency_hz <= 0) g.frequency_hz = around(d_.shake_hz);
      if (g.amplitude <= 0) g.amplitude = around(d_.shake_face_deg);
      break;
    case Action::kPoint:
      if (g.duration_s <= 0) g.duration_s = around(d_.point_hold_s) + 2 * d_.point_raise_s;
      break;
  }
  return g;
}

const Gesture& BodySim::Add(Gesture g) {
  play_.push_back(Instantiate(g));
  return play_.back();
}

double BodySim::DurationOf(const Gesture& g) const {
  if (g.duration_s > 0) return g.duration_s;
  switch (g.action) {
    case Action::kWave:
      return d_.wave_s + 2 * kWaveRaiseS;
    case Action::kNod:
      return d_.nod_s;
    case Action::kShake:
      return d_.shake_s;
    case Action::kPoint:
      return d_.point_hold_s + 2 * d_.point_raise_s;
  }
  return 1;
}

std::vector<std::pair<double, double>> BodySim::Intervals() const {
  std::vector<std::pair<double, double>> out;
  for (const auto& g : play_) out.push_back({g.start_s, g.start_s + DurationOf(g)});
  return out;
}

ingest::BodySample BodySim::At(double t) {
  const float H = p_.height_m;
  const Eigen::Vector3f base = p_.feet;
  auto at = [&](float dx, float h, float dz = 0) {
    return Eigen::Vector3f(base.x() + dx, base.y() + h, base.z() + dz);
  };
  std::array<Eigen::Vector3f, kinect::kJointCount> j;
  // Trunk and legs (facing −z: the person looks at the sensor).
  j[Joint::kSpineBase] = at(0, 0.53f * H);
  j[Joint::kSpineMid] = at(0, 0.67f * H);
  j[Joint::kSpineShoulder] = at(0, 0.818f * H);
  j[Joint::kNeck] = at(0, 0.86f * H);
  j[Joint::kHipLeft] = at(-0.095f * H, 0.52f * H);
  j[Joint::kHipRight] = at(0.095f * H, 0.52f * H);
  j[Joint::kKneeLeft] = at(-0.09f * H, 0.285f * H);
  j[Joint::kKneeRight] = at(0.09f * H, 0.285f * H);
  j[Joint::kAnkleLeft] = at(-0.09f * H, 0.039f * H);
  j[Joint::kAnkleRight] = at(0.09f * H, 0.039f * H);
  j[Joint::kFootLeft] = at(-0.09f * H, 0.01f * H, -0.08f);
  j[Joint::kFootRight] = at(0.09f * H, 0.01f * H, -0.08f);
  const Eigen::Vector3f shoulder[2] = {at(-0.13f * H, 0.818f * H), at(0.13f * H, 0.818f * H)};
  j[Joint::kShoulderLeft] = shoulder[0];
  j[Joint::kShoulderRight] = shoulder[1];
  const float upper = kUpperArm * H, fore = kForearm * H, hand_len = kHand * H;

  // Arms at rest, hanging slightly outwards; gestures blend in.
  Eigen::Vector3f upper_dir[2] = {Eigen::Vector3f(-0.1f, -1, 0).normalized(),
                                  Eigen::Vector3f(0.1f, -1, 0).normalized()};
  Eigen::Vector3f fore_dir[2] = {Eigen::Vector3f(-0.05f, -1, -0.15f).normalized(),
                                 Eigen::Vector3f(0.05f, -1, -0.15f).normalized()};
  float head_pitch_deg = 0, head_yaw_deg = 0;
  for (const Gesture& g : play_) {
    const double dur = DurationOf(g), x = t - g.start_s;
    if (x < 0 || x > dur) continue;
    const int s = g.arm == Side::kRight ? 1 : 0;
    const float out = s == 1 ? 1.0f : -1.0f;  // the arm's outward x
    switch (g.action) {
      case Action::kWave: {
        // The arm is raised, swings, and is lowered: the swings begin once it is up and end
        // before it comes down, as HuPBA and the TestSequences label the swinging and as
        // gesture-stats counts its half swings (over UTKinect's and MSR Action3D's labels, which
        // run from the raise to the lowering, the count is the same over the frames with the hand
        // raised alone: the raise and the lowering add no swing). Until 2026-12-22 the swings ran
        // from the gesture's first frame and the raise and the lowering blended into them: a
        // simulated wave of 2-3 half swings showed one swing of the raised hand (the first went by
        // while the arm came up, the last while it went down), where a recorded one shows its 2-3
        // and the sideways moves of its raise and lowering besides: 6 of the 10 simulated waves
        // under 3 half swings were missed, none of the 5 recorded ones (people.yaml).
        const double raise = std::min(kWaveRaiseS, dur / 2);
        const float w = std::min(Smooth(x / raise), Smooth((dur - x) / raise));
        const double hz = g.frequency_hz > 0 ? g.frequency_hz : d_.wave_hz;
        const double amp = g.amplitude > 0 ? g.amplitude : wave_swing_;
        // Positive swings go towards the person's right (the right arm's outer end, the left
        // arm's inner one); `first` turns them so that the end the hand reaches first is the
        // outer one when the person reaches that first.
        const double first = d_.wave_outward_first ? 1.0 : -1.0;
        const double swung = std::clamp(x - raise, 0.0, dur - 2 * raise);
        // The raised hand arrives at one end of its swing, not at its middle: the outer end for
        // a person who reaches it first (wave_outward_first, gesture-stats' outward_first: the
        // first end the raised hand reaches), else the inner one, and swings to the other from
        // there (until 2026-12-22 a sine from the middle, so a brief wave's first swing was half
        // of one). People's does: the first frame with the hand raised lies in the outer or inner
        // third of the raised frames' sideways range in 46 of the 52 labelled waves of HuPBA, the
        // TestSequences and UTKinect (HuPBA's and the TestSequences' labels start at the inner
        // end, UTKinect's, which take in the raise, at the outer end in 13 of 14).
        const double swing = amp * std::cos(2 * kPi * hz * swung);
        if (d_.wave_style == WaveStyle::kBentElbow) {
          Eigen::Vector3f u, f;
          BentElbowArm(out, static_cast<float>(swing * first * out), rock_, &u, &f);
          upper_dir[s] = ((1 - w) * upper_dir[s] + w * u).normalized();
          fore_dir[s] = ((1 - w) * fore_dir[s] + w * f).normalized();
          break;
        }
        // A straight arm about the shoulder, swinging about its centre (Population::
        // straight_centre_rad: people swing the raised arm over the head more than out to the
        // side); with both arms, the other one mirrors it (in and out together).
        for (int a : {s, 1 - s}) {
          if (a != s && d_.wave_style != WaveStyle::kTwoHanded) continue;
          const float o = a == 1 ? 1.0f : -1.0f;
          const float phi =
              static_cast<float>(o * (d_.wave_centre_rad + first * swing));  // 0: straight up
          const Eigen::Vector3f dir =
              Eigen::Vector3f(std::sin(phi), std::cos(phi), -0.1f).normalized();
          upper_dir[a] = ((1 - w) * upper_dir[a] + w * dir).normalized();
          fore_dir[a] = ((1 - w) * fore_dir[a] + w * dir).normalized();
        }
        break;
      }
      case Action::kPoint: {
        const double raise = d_.point_raise_s;
        const float w = std::min(Smooth(x / raise), Smooth((dur - x) / raise));
        // The forearm (elbow to hand: the paper's pointing ray) aims from the elbow at the target,
        // with a personal aiming error; the upper arm meets it at the elbow's bend, swivelled
        // about the ray (from hanging below it, 0, to raised above it, pi) to the angle that puts
        // the hand nearest the person's own distance from the hip (Defaults::point_hand_hip_m).
        constexpr float kDeg = static_cast<float>(kPi / 180);
        Eigen::Vector3f away = g.target - shoulder[s];
        away.y() = 0;
        const Eigen::Vector3f aimed_at = g.target + p_.overshoot_m * away.normalized();
        auto aim_from = [&](const Eigen::Vector3f& from) {
          Eigen::Vector3f d = (aimed_at - from).normalized();
          const Eigen::Vector3f axis = d.cross(Eigen::Vector3f::UnitY()).normalized();
          d = Eigen::AngleAxisf(p_.aim_elevation_deg * kDeg, axis) * d;
          return Eigen::AngleAxisf(p_.aim_azimuth_deg * kDeg, Eigen::Vector3f::UnitY()) * d;
        };
        const float bend = static_cast<float>(kPi) - d_.point_elbow_rad;
        const Eigen::Vector3f& hip = j[s == 1 ? Joint::kHipRight : Joint::kHipLeft];
        Eigen::Vector3f u = Eigen::Vector3f::UnitY(), f = aim_from(shoulder[s]);
        float best = std::numeric_limits<float>::infinity();
        for (int k = 0; k <= 32; ++k) {
          Eigen::Vector3f fk = aim_from(shoulder[s]), uk;
          for (int it = 0; it < 4;
               ++it) {  // the elbow moves the ray's origin: a few rounds settle it
            const Eigen::Vector3f axis = fk.cross(Eigen::Vector3f::UnitY()).normalized();
            uk = Eigen::AngleAxisf(static_cast<float>(kPi * k / 32), fk) *
                 (Eigen::AngleAxisf(-bend, axis) * fk);
            fk = aim_from(shoulder[s] + upper * uk);
          }
          const Eigen::Vector3f hand = shoulder[s] + upper * uk + (fore + hand_len) * fk;
          const float miss = std::fabs((hand - hip).norm() - d_.point_hand_hip_m);
          if (miss < best) best = miss, u = uk, f = fk;
        }
        upper_dir[s] = ((1 - w) * upper_dir[s] + w * u).normalized();
        fore_dir[s] = ((1 - w) * fore_dir[s] + w * f).normalized();
        break;
      }
      case Action::kNod: {
        const float w = std::min(Smooth(x / 0.3), Smooth((dur - x) / 0.3));
        const double hz = g.frequency_hz > 0 ? g.frequency_hz : d_.nod_hz;
        const double amp = g.amplitude > 0 ? g.amplitude : d_.nod_face_deg;
        head_pitch_deg +=
            static_cast<float>(w * amp * (1 - std::cos(2 * kPi * hz * x)));  // down and back
        break;
      }
      case Action::kShake: {
        const float w = std::min(Smooth(x / 0.3), Smooth((dur - x) / 0.3));
        const double hz = g.frequency_hz > 0 ? g.frequency_hz : d_.shake_hz;
        const double amp = g.amplitude > 0 ? g.amplitude : d_.shake_face_deg;
        head_yaw_deg += static_cast<float>(w * amp * std::sin(2 * kPi * hz * x));
        break;
      }
    }
  }
  const int hands[2] = {Joint::kHandLeft, Joint::kHandRight},
            elbows[2] = {Joint::kElbowLeft, Joint::kElbowRight},
            wrists[2] = {Joint::kWristLeft, Joint::kWristRight},
            tips[2] = {Joint::kHandTipLeft, Joint::kHandTipRight},
            thumbs[2] = {Joint::kThumbLeft, Joint::kThumbRight};
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector3f e = shoulder[s] + upper * upper_dir[s];
    const Eigen::Vector3f w = e + fore * fore_dir[s];
    j[elbows[s]] = e;
    j[wrists[s]] = w;
    j[hands[s]] = w + hand_len * fore_dir[s];
    j[tips[s]] = w + 2.2f * hand_len * fore_dir[s];
    j[thumbs[s]] = w + 1.2f * hand_len * fore_dir[s] + Eigen::Vector3f(0, 0, -0.03f);
  }
  // The head joint tilts forward with a nod: about 0.45 of the face's pitch (15° of 35° measured).
  const float hp = static_cast<float>(0.43 * head_pitch_deg * kPi / 180);
  const float neck_head = 0.07f * H;
  j[Joint::kHead] = j[Joint::kNeck] + neck_head * Eigen::Vector3f(0, std::cos(hp), -std::sin(hp));

  ingest::BodySample out;
  out.body_id = 72057594037930000ull;
  out.skeleton.tracked = true;
  // Joint noise is correlated in time (the Kinect smooths its joints): an AR(1) process per joint
  // with the given standard deviation and a correlation of 0.95 from one frame to the next (HuPBA's
  // head joint moves by tenths of a degree per frame about the neck when still).
  std::normal_distribution<float> jitter(0, 1);
  std::uniform_real_distribution<float> u01(0, 1);
  const bool dropout = u01(rng_) < p_.dropout_probability;
  constexpr float kCorr = 0.95f;
  const float innovation = p_.joint_noise_m * std::sqrt(1 - kCorr * kCorr);
  truth_ = j;
  for (int k = 0; k < kinect::kJointCount; ++k) {
    noise_[k] =
        kCorr * noise_[k] + innovation * Eigen::Vector3f(jitter(rng_), jitter(rng_), jitter(rng_));
    out.skeleton.joint[k] = j[k] + noise_[k];
    out.skeleton.tracking[k] = kinect::Tracking::kTracked;
  }
  if (dropout)
    for (int k : {Joint::kElbowRight, Joint::kWristRight, Joint::kHandRight})
      out.skeleton.tracking[k] = kinect::Tracking::kNotTracked;
  // Now and then the sensor loses the whole body for a moment (a Poisson process in time).
  const double dt = last_t_ < 0 ? 0 : std::max(0.0, t - last_t_);
  last_t_ = t;
  if (t >= lost_until_ && u01(rng_) < p_.body_losses_per_min / 60.0 * dt)
    lost_until_ = t + 0.2 + 0.8 * u01(rng_);
  if (t < lost_until_) {
    out.skeleton.tracked = false;
    for (int k = 0; k < kinect::kJointCount; ++k) {
      out.skeleton.joint[k].setZero();
      out.skeleton.tracking[k] = kinect::Tracking::kNotTracked;
    }
    out.face.tracked = false;
    return out;
  }
  // The face: lost when the head is bowed far down (as in HuPBA's nods: 33% of frames without a
  // face).
  std::normal_distribution<float> face_noise(0, 1.5f);
  const float pitch = head_pitch_deg + face_noise(rng_), yaw = head_yaw_deg + face_noise(rng_);
  out.face.tracked = pitch < 30.0f && std::fabs(yaw) < 60.0f;
  if (out.face.tracked) {
    out.face.pitch = pitch;
    out.face.yaw = yaw;
    out.face.roll = face_noise(rng_);
  }
  return out;
}

}  // namespace deixis::sim
