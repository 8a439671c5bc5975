// The simulated person (issue: the simulator): a Kinect v2 skeleton of a given height standing on
// the floor facing the sensor, animated through a screenplay of gestures whose durations,
// amplitudes and speeds default to what people do in the real recordings (`deixis gesture-stats`
// on ../shared/data/hr2i_hupba; docs/results.md, "How people perform the gestures"). Plain logic,
// seeded: the same seed gives the same frames.
//
// Body proportions are Drillis & Contini's (segment lengths as fractions of the height).
// Coordinates: camera space, metres, y up, z forward; the person faces the sensor, so their right
// is +x (as the Kinect reports it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/datasets/hr2i_reader.h"

namespace deixis::sim {

enum class Action { kWave, kPoint, kNod, kShake };
enum class Side { kLeft, kRight };

struct Gesture {
  Action action;
  double start_s = 0;
  double duration_s = 0;  // 0: the measured mean for the action
  Side arm = Side::kRight;
  Eigen::Vector3f target{0, 0, 0};  // kPoint: a point on the floor
  double frequency_hz = 0;          // 0: the measured mean
  double amplitude = 0;  // 0: the measured mean (wave: forearm swing, rad; nod/shake: deg)
};

struct Person {
  float height_m = 1.72f;
  Eigen::Vector3f feet{0, -0.7f, 2.3f};  // between the feet, on the floor
  float joint_noise_m = 0.0015f;         // Kinect v2 joint jitter (smoothed by the SDK: see At())
  float dropout_probability = 0.005f;    // a frame whose arm joints are lost
  float body_losses_per_min = 0.5f;      // the whole body lost for 0.2-1 s (tracked = false)
  // Where the arm actually points, around the target: a personal bias (degrees) in elevation
  // (+: points further) and azimuth (+: to the sensor's +x). Not measured in ../shared/data (no
  // recording there has the pointed object's position): an assumption, see docs/results.md.
  float aim_elevation_deg = 0.0f;
  float aim_azimuth_deg = 0.0f;
  // People point beyond the object (paper 2.1.4, which moves the pointed location back by 10 cm
  // for it): the forearm aims this far past it, along the floor.
  float overshoot_m = 0.10f;
};

// How one person waves: the bent-elbow wave of the HuPBA users (the forearm upright, swinging
// about the elbow), a straight arm swinging over the head about the shoulder (MSR Action3D's high
// arm wave), or both straight arms swinging in and out together over the head (UTKinect's
// waveHands, MSR's two hand wave).
enum class WaveStyle { kBentElbow = 0, kStraightArm = 1, kTwoHanded = 2 };
const char* WaveStyleName(WaveStyle w);

// How long a wave's raise of the arm takes, before its swings, and its lowering, after them (s):
// the blend from the hanging arm to the waving one and back that the simulator has always used.
// Over HuPBA's and the TestSequences' 38 waves, from the hand leaving its hip (0.25 m) to the
// labelled swinging: median 0.58 s (quartiles 0.39-0.89); from the swinging's end back to the
// hip 0.83 s (pauses included). Shorter than people's: the simulated wave's end, which the
// response time is measured from, comes no later than a person's would.
inline constexpr double kWaveRaiseS = 0.4;

// How one person performs the gestures (their "style"). The defaults are only placeholders for a
// scenario that gives no style; simulated users are drawn from a Population.
struct Defaults {
  // wave_s: how long the swinging lasts, between the raise and the lowering (kWaveRaiseS each).
  double wave_s = 2.2, wave_hz = 1.0, wave_swing_rad = 0.7;
  double wave_centre_rad = 0.88;  // straight arm and two hands: the swing's centre from upright
  // Bent elbow: how far the hand goes sideways, peak to peak (m); the upper arm rocks with the
  // forearm to take it there. 0: the forearm alone turns, about a still elbow.
  double wave_hand_m = 0;
  // Bent elbow, with wave_hand_m: how far the hand rises and falls over a swing, per metre it goes
  // sideways (gesture-stats' bent_rise_per_travel). The forearm's swing and the rock are then
  // those that give both (wave_swing_rad is not used); 0: wave_swing_rad and the rock alone.
  double wave_rise = 0;
  WaveStyle wave_style = WaveStyle::kBentElbow;
  // The raised hand swings out to its side first (else in across the body first).
  bool wave_outward_first = true;
  double nod_s = 3.1, nod_hz = 0.73, nod_face_deg = 17.5;
  double shake_s = 3.0, shake_hz = 1.08, shake_face_deg = 37.5;
  double point_hold_s = 1.6, point_raise_s = 0.5;
  float point_elbow_rad = 2.86f;
  // How far the pointing hand is from the hip on its side (m; features.h's δp): real people raise
  // the whole arm to point (HuPBA and TestSequence: 0.58 ± 0.12 m across people), which the
  // elbow's bend and the forearm's aim alone do not say. The elbow swivels about the pointing ray
  // until the hand is that far from the hip (as near as the arm allows).
  float point_hand_hip_m = 0.58f;
  // The spread of one person's repetitions around their own style (relative std of duration,
  // frequency and amplitude), from the same recordings: within a subject about 10%.
  double repeat_spread = 0.10;
};

// The population the simulated users are drawn from: each figure's mean and std across people,
// as `deixis gesture-stats --population FILE` measures them on the recordings (the committed
// profiles/scenarios/population.yaml, which a test re-derives), and the share of each wave style.
struct Population {
  struct Spread {
    double mean = 0, sd = 0;
  };
  // Peak-to-peak swings: of the elbow angle for bent-elbow waves, of the arm about the shoulder
  // for straight-arm ones (radians).
  // A wave's duration (labelled, from the raise to the lowering) and frequency, and how many half
  // swings it has (gesture-stats' half_swings). The simulator draws the count and the frequency,
  // which are nearly independent across people's waves, and derives the duration from them;
  // wave_s is the measured duration, for comparison.
  Spread wave_s, wave_hz, wave_half_swings, bent_swing_rad, straight_swing_rad;
  Spread bent_hand_m;  // bent-elbow waves: the hand's sideways travel, peak to peak (m)
  Spread bent_rise;    // bent-elbow waves: the hand's rise and fall over a swing per its travel
  // Where straight-arm and two-handed swings are centred: the arm's angle from upright in the
  // frontal plane, outwards positive (radians).
  Spread straight_centre_rad;
  double straight_arm_share = 0, two_handed_share = 0;  // of people's waves
  // Of bent-elbow and of straight-arm or two-handed wavers, the share who swing the raised hand
  // out to its side first (the others swing it in across the body first).
  double bent_outward_first_share = 1, straight_outward_first_share = 1;
  // Nods and shakes likewise: the count of half swings and the frequency are drawn, the duration
  // derived (nod_s and shake_s are the measured durations, for comparison).
  Spread nod_s, nod_hz, nod_face_deg, shake_s, shake_hz, shake_face_deg, point_hold_s,
      point_elbow_rad, point_hand_hip_m;
  Spread nod_half_swings, shake_half_swings;
  std::string provenance;
};
Status ReadPopulation(const std::string& path, Population* out);
Status WritePopulation(const std::string& path, const Population& p);

// A person drawn from `pop` (clipped to what people can do); the same rng state gives the same
// person.
Defaults DrawStyle(std::mt19937_64& rng, const Population& pop);

class BodySim {
 public:
  BodySim(const Person& p, std::vector<Gesture> screenplay, uint64_t seed, const Defaults& d = {});
  // The body at time t (seconds from the start), with noise and dropouts.
  ingest::BodySample At(double t);
  // The same body without noise or dropouts (what the depth camera sees of it).
  const std::array<Eigen::Vector3f, kinect::kJointCount>& true_joints() const { return truth_; }
  // A gesture decided on during the run (an answer to a question); returns it as performed, with
  // its duration, frequency and amplitude filled in.
  const Gesture& Add(Gesture g);
  // The screenplay as performed: every gesture with its duration, frequency and amplitude.
  const std::vector<Gesture>& gestures() const { return play_; }
  // The labelled interval [begin, end] (seconds) of each gesture of the screenplay.
  std::vector<std::pair<double, double>> Intervals() const;
  float height() const { return p_.height_m; }

 private:
  struct Active {
    const Gesture* g;
    double phase;   // seconds since its start
    double weight;  // 0..1, ramps in and out
  };
  double DurationOf(const Gesture& g) const;
  Gesture Instantiate(Gesture g);
  Person p_;
  std::vector<Gesture> play_;
  Defaults d_;
  float rock_ = 0;         // bent-elbow waves: the whole arm's turn per radian of the forearm's
  double wave_swing_ = 0;  // the forearm's (or arm's) swing: d_.wave_swing_rad, or fitted
  std::mt19937_64 rng_, style_rng_;
  std::array<Eigen::Vector3f, kinect::kJointCount> noise_{}, truth_{};
  double last_t_ = -1, lost_until_ = -1;
};

}  // namespace deixis::sim
