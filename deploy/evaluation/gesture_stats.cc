#include "deploy/evaluation/gesture_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "operators/gestures/features.h"
#include "operators/gestures/gesture_bank.h"

namespace deixis::eval {
namespace {

constexpr double kFps = 30.0;
constexpr double kDeg = 180.0 / M_PI;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}
double PeakToPeak(const std::vector<double>& v) { return Quantile(v, 0.95) - Quantile(v, 0.05); }
double Mean(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}
// Oscillations per second: half swings (below), halved, over the labelled duration.
double Frequency(const std::vector<double>& v, double seconds) {
  if (!(seconds > 0)) return std::nan("");
  return HalfSwings(v) / 2.0 / seconds;
}

// The frames of v's extremes, one per stretch beyond a dead band of a tenth of its range either
// side of its mean, alternating sides (empty for fewer than 4 samples).
std::vector<size_t> SwingExtremes(const std::vector<double>& v) {
  std::vector<size_t> at;
  if (v.size() < 4) return at;
  const double m = Mean(v), band = 0.2 * PeakToPeak(v) / 2;
  int side = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const int s = v[i] > m + band ? 1 : v[i] < m - band ? -1 : 0;
    if (s == 0) continue;
    if (s != side) {
      at.push_back(i);
      side = s;
    } else if (s > 0 ? v[i] > v[at.back()] : v[i] < v[at.back()]) {
      at.back() = i;
    }
  }
  return at;
}
}  // namespace

double HalfSwings(const std::vector<double>& v) {
  if (v.size() < 4) return std::nan("");
  const size_t stretches = SwingExtremes(v).size();  // crossings of the band: one fewer
  return stretches > 0 ? static_cast<double>(stretches - 1) : 0.0;
}

double SwingTravel(const std::vector<double>& v) {
  const std::vector<size_t> at = SwingExtremes(v);
  if (at.size() < 2) return std::nan("");
  std::vector<double> travel;
  for (size_t k = 1; k < at.size(); ++k) travel.push_back(std::fabs(v[at[k]] - v[at[k - 1]]));
  return Quantile(travel, 0.5);
}

double SwingRise(const std::vector<double>& x, const std::vector<double>& h) {
  const std::vector<size_t> at = SwingExtremes(x);
  if (at.size() < 2 || h.size() != x.size()) return std::nan("");
  std::vector<double> ratio;
  for (size_t k = 1; k < at.size(); ++k) {
    const auto [lo, hi] = std::minmax_element(h.begin() + at[k - 1], h.begin() + at[k] + 1);
    const double travel = std::fabs(x[at[k]] - x[at[k - 1]]);
    if (travel > 0) ratio.push_back((*hi - *lo) / travel);
  }
  return ratio.empty() ? std::nan("") : Quantile(ratio, 0.5);
}

double OutwardFirst(const std::vector<double>& raised) {
  const double outer = Quantile(raised, 0.95), inner = Quantile(raised, 0.05);
  const double band = 0.25 * (outer - inner);
  if (raised.size() < 10 || !(band > 0.01)) return std::nan("");
  for (double v : raised)
    if (v >= outer - band || v <= inner + band) return v >= outer - band ? 1.0 : 0.0;
  return std::nan("");
}

GestureStats MeasureGestures(const std::vector<ingest::Sequence>& seqs) {
  // [gesture][figure][subject] -> values
  std::map<std::string, std::map<std::string, std::map<std::string, std::vector<double>>>> raw;
  for (const auto& s : seqs) {
    for (const auto& iv : s.labels) {
      if (s.unscored[static_cast<int>(iv.gesture)]) continue;
      const std::string g = ingest::GestureName(iv.gesture);
      auto add = [&](const std::string& name, double v) {
        if (std::isfinite(v)) raw[g][name][s.subject].push_back(v);
      };
      const double seconds = (iv.end - iv.begin + 1) / kFps;
      add("duration_s", seconds);
      std::vector<double> lx[2], ly[2], elbow[2], hip[2], elev[2], reach[2], arm_angle[2],
          out_raised[2], lx_raised[2], ly_raised[2], elbow_raised[2], pitch, yaw, fpitch;
      int faces = 0;
      for (int i = iv.begin; i <= iv.end; ++i) {
        const auto& sk = s.recording.frames[i].skeleton;
        for (int side = 0; side < 2; ++side) {
          const auto a =
              features::ComputeArm(sk, side ? features::Side::kRight : features::Side::kLeft, {});
          if (!a.valid) continue;
          lx[side].push_back(a.hand.x() - a.shoulder.x());
          ly[side].push_back(a.hand.y() - sk.joint[kinect::kHead].y());
          elbow[side].push_back(a.elbow_angle);
          hip[side].push_back(a.hip_hand);
          reach[side].push_back((a.hand - a.shoulder).norm());
          // The arm's angle from upright in the frontal plane, outwards positive (the person's
          // right is +x in every reader's frame): negative when the hand crosses over the head.
          // Only while the hand is above its shoulder: MSR Action3D labels the whole clip, the hand
          // at rest by the hip included.
          const float out = side ? a.hand.x() - a.shoulder.x() : a.shoulder.x() - a.hand.x();
          if (a.hand.y() > a.shoulder.y() - 0.15f) {
            out_raised[side].push_back(out);
            lx_raised[side].push_back(a.hand.x() - a.shoulder.x());
            ly_raised[side].push_back(a.hand.y() - a.shoulder.y());
            elbow_raised[side].push_back(a.elbow_angle);
          }
          if (a.hand.y() > a.shoulder.y())
            arm_angle[side].push_back(std::atan2(out, a.hand.y() - a.shoulder.y()));
          const Eigen::Vector3f d = (a.hand - a.elbow).normalized();
          elev[side].push_back(std::asin(std::clamp(-d.y(), -1.0f, 1.0f)) *
                               kDeg);  // below horizontal
        }
        bool hv;
        float hp, ht;
        gestures::HeadAngles(sk, &hv, &hp, &ht);
        if (hv) pitch.push_back(hp);
        const auto& f = s.recording.frames[i].face;
        if (f.tracked) {
          ++faces;
          yaw.push_back(f.yaw);
          fpitch.push_back(f.pitch);
        }
      }
      add("face_tracked_fraction", static_cast<double>(faces) / (iv.end - iv.begin + 1));
      // The arm that moves (or is raised) most is the gesturing one; for a point, the arm held
      // out: the hand further from its hip (eq. 8's T_d). A point is labelled over the hold, when
      // the pointing arm is still, and until 2026-12-19 the moving-arm rule took the other arm's
      // small motions in 8 of the 47 recorded points (its hand hanging 0.12-0.20 m from the hip):
      // the simulated people pointed with hands nearer the hip than anyone recorded.
      const int arm =
          iv.gesture == ingest::Gesture::kPointAt
              ? (hip[0].empty() || Quantile(hip[1], 0.5) >= Quantile(hip[0], 0.5) ? 1 : 0)
              : (PeakToPeak(lx[1]) + PeakToPeak(ly[1]) >= PeakToPeak(lx[0]) + PeakToPeak(ly[0])
                     ? 1
                     : 0);
      switch (iv.gesture) {
        case ingest::Gesture::kWave: {
          add("hand_lateral_p2p_m", PeakToPeak(lx[arm]));
          add("frequency_hz", Frequency(lx[arm], seconds));
          // How many times the hand crosses the middle of its sideways range: people wave a
          // number of swings, whatever their speed (over the four populations' 115 waves the
          // count and the frequency are nearly independent, r = 0.11, while duration and
          // frequency are not, r = -0.68): what the simulator draws, with the frequency.
          add("half_swings", HalfSwings(lx[arm]));
          add("hand_above_head_m", Mean(ly[arm]));
          add("elbow_angle_rad", Mean(elbow[arm]));
          add("elbow_angle_p2p_rad", PeakToPeak(elbow[arm]));
          // The wave's style. Straight arm: the elbow open beyond 2.5 rad (143°) on average
          // (HuPBA's bent-elbow waves average 1.6-2.2, MSR's high arm waves 2.7-3.0). Two hands:
          // the other hand sweeps sideways at least half as far.
          // The three are disjoint: a two-handed wave is not also counted as a straight-arm one.
          // Which way the raised hand first goes: out to its side of the body (1) or in across it
          // (0), over the frames with the hand raised (above the shoulder less 0.15 m: a
          // bent-elbow wave dips at its outer end). People raise the hand to one side or the
          // other before they swing it (bent-elbow wavers mostly in front of the body, whole-arm
          // wavers out to the side), and the simulator must not choose for them.
          const double first = OutwardFirst(out_raised[arm]);
          add("outward_first_share", first);
          const bool straight = Mean(elbow[arm]) >= 2.5;
          const bool two = PeakToPeak(lx[1 - arm]) >= 0.5 * PeakToPeak(lx[arm]);
          add("two_handed_share", two ? 1.0 : 0.0);
          add(straight || two ? "straight_outward_first_share" : "bent_outward_first_share", first);
          add("straight_arm_share", straight && !two ? 1.0 : 0.0);
          if (straight || two) {
            // Where the sweep of an arm swinging about its shoulder is centred (the middle of its
            // range of angles from upright): the simulator's straight-arm and two-handed waves.
            const auto [lo, hi] = std::minmax_element(arm_angle[arm].begin(), arm_angle[arm].end());
            if (lo != arm_angle[arm].end()) add("arm_centre_rad", 0.5 * (*lo + *hi));
          }
          if (straight) {
            // The arm's sweep about the shoulder: the hand's sideways travel over its reach.
            const double r = Mean(reach[arm]);
            if (r > 0.1)
              add("straight_swing_p2p_rad",
                  2 * std::asin(std::min(1.0, PeakToPeak(lx[arm]) / 2 / r)));
          } else {
            // The elbow's swing and how far the hand goes sideways (people rock the upper arm
            // too, so the hand goes further than a forearm turning about a still elbow would take
            // it), over the frames with the hand raised, as for outward_first: the swinging, what
            // the simulator's bent-elbow wave does once the arm is up (until 2026-12-20 over the
            // whole label, which UTKinect and MSR Action3D draw from the raise to the lowering:
            // elbow 1.39 rad peak to peak then, 1.36 now). The population's travel is a swing's,
            // extreme to extreme (bent_hand_swing_m; the peak to peak also counts a drifting
            // centre), and how far the hand rises and falls over it per metre sideways
            // (bent_rise_per_travel, 0.33-0.36 in each dataset), which the simulator's wave
            // reproduces (sim_body.cc, FitBentWave).
            add("bent_swing_p2p_rad", PeakToPeak(elbow_raised[arm]));
            add("bent_hand_p2p_m", PeakToPeak(lx_raised[arm]));
            add("bent_hand_swing_m", SwingTravel(lx_raised[arm]));
            add("bent_rise_per_travel", SwingRise(lx_raised[arm], ly_raised[arm]));
          }
          break;
        }
        case ingest::Gesture::kNod:
          add("head_pitch_p2p_deg", PeakToPeak(pitch));
          add("face_pitch_p2p_deg", PeakToPeak(fpitch));
          add("frequency_hz", Frequency(pitch, seconds));
          add("half_swings", HalfSwings(pitch));  // what the simulator draws, as for waves
          break;
        case ingest::Gesture::kNegate:
          add("face_yaw_p2p_deg", PeakToPeak(yaw));
          add("frequency_hz", Frequency(yaw, seconds));
          add("half_swings", HalfSwings(yaw));
          break;
        case ingest::Gesture::kPointAt: {
          add("elbow_angle_rad", Quantile(elbow[arm], 0.5));
          add("hand_hip_m", Quantile(hip[arm], 0.5));
          add("forearm_below_horizontal_deg", Quantile(elev[arm], 0.5));
          std::vector<double> steps;
          for (size_t k = 1; k < lx[arm].size(); ++k)
            steps.push_back(std::fabs(lx[arm][k] - lx[arm][k - 1]));
          add("hand_step_p95_m", Quantile(steps, 0.95));
          break;
        }
      }
    }
  }
  GestureStats out;
  for (const auto& [g, figures] : raw)
    for (const auto& [name, subjects] : figures) {
      std::vector<double> means;
      int n = 0;
      Spread sp;
      sp.min = std::numeric_limits<double>::infinity();
      sp.max = -sp.min;
      for (const auto& [sub, v] : subjects) {
        means.push_back(Mean(v));
        n += static_cast<int>(v.size());
        for (double x : v) sp.min = std::min(sp.min, x), sp.max = std::max(sp.max, x);
      }
      sp.mean = Mean(means);
      double ss = 0;
      for (double m : means) ss += (m - sp.mean) * (m - sp.mean);
      sp.std = means.size() > 1 ? std::sqrt(ss / (means.size() - 1)) : 0;
      sp.subjects = static_cast<int>(means.size());
      sp.instances = n;
      out.by_gesture[g][name] = sp;
    }
  return out;
}

sim::Population PopulationFrom(const GestureStats& st, const std::string& provenance) {
  sim::Population p;
  p.provenance = provenance;
  auto get = [&](const char* g, const char* f) {
    const auto gi = st.by_gesture.find(g);
    if (gi == st.by_gesture.end()) return sim::Population::Spread{std::nan(""), std::nan("")};
    const auto fi = gi->second.find(f);
    if (fi == gi->second.end()) return sim::Population::Spread{std::nan(""), std::nan("")};
    return sim::Population::Spread{fi->second.mean, fi->second.std};
  };
  p.wave_s = get("wave", "duration_s");
  p.wave_half_swings = get("wave", "half_swings");
  p.wave_hz = get("wave", "frequency_hz");
  p.bent_swing_rad = get("wave", "bent_swing_p2p_rad");
  p.bent_hand_m = get("wave", "bent_hand_swing_m");
  p.bent_rise = get("wave", "bent_rise_per_travel");
  p.straight_swing_rad = get("wave", "straight_swing_p2p_rad");
  p.straight_centre_rad = get("wave", "arm_centre_rad");
  p.straight_arm_share = get("wave", "straight_arm_share").mean;
  p.two_handed_share = get("wave", "two_handed_share").mean;
  p.bent_outward_first_share = get("wave", "bent_outward_first_share").mean;
  p.straight_outward_first_share = get("wave", "straight_outward_first_share").mean;
  p.nod_s = get("nod", "duration_s");
  p.nod_hz = get("nod", "frequency_hz");
  p.nod_half_swings = get("nod", "half_swings");
  p.nod_face_deg = get("nod", "face_pitch_p2p_deg");
  p.shake_s = get("negate", "duration_s");
  p.shake_hz = get("negate", "frequency_hz");
  p.shake_half_swings = get("negate", "half_swings");
  p.shake_face_deg = get("negate", "face_yaw_p2p_deg");
  p.point_hold_s = get("point_at", "duration_s");
  p.point_elbow_rad = get("point_at", "elbow_angle_rad");
  p.point_hand_hip_m = get("point_at", "hand_hip_m");
  return p;
}

}  // namespace deixis::eval
