#include "deploy/evaluation/gesture_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "operators/dtw_bank/gesture_bank.h"
#include "operators/skeleton_features/features.h"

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
// Oscillations per second: crossings of the mean, with a dead band of a fifth of the range so
// that noise does not count, halved.
double Frequency(const std::vector<double>& v, double seconds) {
  if (v.size() < 4 || !(seconds > 0)) return std::nan("");
  const double m = Mean(v), band = 0.2 * PeakToPeak(v) / 2;
  int side = 0, crossings = 0;
  for (double x : v) {
    const int s = x > m + band ? 1 : x < m - band ? -1 : 0;
    if (s != 0 && side != 0 && s != side) ++crossings;
    if (s != 0) side = s;
  }
  return crossings / 2.0 / seconds;
}

}  // namespace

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
      std::vector<double> lx[2], ly[2], elbow[2], hip[2], elev[2], pitch, yaw, fpitch;
      int faces = 0;
      for (int i = iv.begin; i <= iv.end; ++i) {
        const auto& sk = s.recording.frames[i].skeleton;
        for (int side = 0; side < 2; ++side) {
          const auto a = features::ComputeArm(sk, side ? features::Side::kRight : features::Side::kLeft, {});
          if (!a.valid) continue;
          lx[side].push_back(a.hand.x() - a.shoulder.x());
          ly[side].push_back(a.hand.y() - sk.joint[kinect::kHead].y());
          elbow[side].push_back(a.elbow_angle);
          hip[side].push_back(a.hip_hand);
          const Eigen::Vector3f d = (a.hand - a.elbow).normalized();
          elev[side].push_back(std::asin(std::clamp(-d.y(), -1.0f, 1.0f)) * kDeg);  // below horizontal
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
      // The arm that moves (or is raised) most is the gesturing one.
      const int arm = PeakToPeak(lx[1]) + PeakToPeak(ly[1]) >= PeakToPeak(lx[0]) + PeakToPeak(ly[0]) ? 1 : 0;
      switch (iv.gesture) {
        case ingest::Gesture::kWave:
          add("hand_lateral_p2p_m", PeakToPeak(lx[arm]));
          add("frequency_hz", Frequency(lx[arm], seconds));
          add("hand_above_head_m", Mean(ly[arm]));
          add("elbow_angle_rad", Mean(elbow[arm]));
          add("elbow_angle_p2p_rad", PeakToPeak(elbow[arm]));
          break;
        case ingest::Gesture::kNod:
          add("head_pitch_p2p_deg", PeakToPeak(pitch));
          add("face_pitch_p2p_deg", PeakToPeak(fpitch));
          add("frequency_hz", Frequency(pitch, seconds));
          break;
        case ingest::Gesture::kNegate:
          add("face_yaw_p2p_deg", PeakToPeak(yaw));
          add("frequency_hz", Frequency(yaw, seconds));
          break;
        case ingest::Gesture::kPointAt: {
          add("elbow_angle_rad", Quantile(elbow[arm], 0.5));
          add("hand_hip_m", Quantile(hip[arm], 0.5));
          add("forearm_below_horizontal_deg", Quantile(elev[arm], 0.5));
          std::vector<double> steps;
          for (size_t k = 1; k < lx[arm].size(); ++k) steps.push_back(std::fabs(lx[arm][k] - lx[arm][k - 1]));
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
      for (const auto& [sub, v] : subjects) {
        means.push_back(Mean(v));
        n += static_cast<int>(v.size());
      }
      Spread sp;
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

}  // namespace deixis::eval
