// The trained gesture parameters and reference models: one YAML file, written by `deixis train`,
// read by skeleton_features (F and D of eq. 1), dtw_bank (models and thresholds) and
// pointing_estimator (the static pointing thresholds).
#pragma once

#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/body/kinect.h"
#include "operators/gestures/head_swings.h"
#include "operators/gestures/streaming_dtw.h"
#include "operators/gestures/wave_swings.h"

namespace deixis::gestures {

// Where a reference model comes from: a recording and its frames (1-based, inclusive; 0: all).
// The parameter file names the source rather than holding the model's numbers, because the
// recordings' terms forbid copying them into the project; the model is rebuilt from it on load.
struct ModelSource {
  std::string path;
  int begin = 0, end = 0;
  bool empty() const { return path.empty(); }
};

struct WaveParams {
  // "dtw": the paper's features and DTW against a template; "swings": the raised hand swinging
  // sideways (wave_swings.h), our model-free recogniser; "both": either of them.
  std::string method = "dtw";
  WaveSwingParams swings;  // for "swings" and "both"
  // δw divided by the arm length (paper 2.1.1 suggests it, its tests did not use it); the model
  // and the stream must agree, so it lives here.
  bool normalize = false;
  float mu = 8.0f;                  // μ_wave, DTW cost threshold (eq. 5)
  float alpha = 0.3f;               // d = α|Δδw| + (1−α)|Δθw| (eq. 4)
  ModelSource source;               // the right arm of this recording's frames
  std::vector<dtw::Feature> model;  // R_wave: (δw, θw) per frame
};

struct FaceParams {
  // "paper": eq. 1 features and DTW against a template (Hamming, eq. 3);
  // "swings": the head-oscillation detector of head_swings.h (our improvement).
  std::string method = "paper";
  int every_f = 1;           // F of eq. 1 (frames)
  float threshold_deg = 10;  // D of eq. 1 (degrees)
};

struct HeadParams {
  float mu = 8.0f;                  // μ_nod or μ_negate (Hamming cost)
  ModelSource source;               // a recording with its face file
  std::vector<dtw::Feature> model;  // R_g: (f_pitch, f_roll, f_yaw) per sample, for F and D above
  SwingParams swings;               // for method "swings"
  // Nods only (method "swings"): which head signal swings. "head": the skeleton's head joint about
  // the neck; "face": the face tracker's pitch, its losses at the nod's lowest point skipped over;
  // "either": both detectors run and the first to recognise the nod gives it. Shakes always use the
  // face yaw.
  std::string signal = "head";
};

struct PointParams {
  float min_hand_hip_m = 0.3f;  // T_d (m)
  float min_elbow_rad = 2.4f;   // T_ea (rad)
  int frames = 10;              // F_p (frames)
  float max_hand_step_m =
      0.04f;  // "d_E(ρ_i, ρ_{i−1}) ≈ 0": the largest hand step that is still (m)
  // Not in eq. 8: the forearm (elbow to hand) may rise at most this far above the horizontal
  // (degrees). A point at something on the floor aims downwards (HuPBA: 18 ± 13° below the
  // horizontal); an arm held up in a straight-arm or two-handed wave is straight, far from the hip
  // and still at the top of each swing, which eq. 8 alone takes for a point.
  float max_rise_deg = 20.0f;
  // Not in eq. 8 either (0 switches each off, the detector then is eq. 8 with the step test):
  // - min_elevation_deg: the arm (shoulder to hand) raised at least this far from the trunk's
  //   downward axis is far enough from the body, as an alternative to T_d. A short person, or
  //   anyone pointing steeply at something near their feet, holds the hand 0.28-0.33 m from the
  //   hip (hr2i TestSequence 3) with the arm 30-35° out; a hanging arm is 5-15° out.
  // - hold_radius_m: still is the hand within this distance of the mean of the hold's last F_p
  //   frames, instead of a step test from one frame to the next: an arm lowered or raised slowly
  //   (1-2 cm a frame) passes the step test for half a second and is not a point; it also starts
  //   the hold when the hand has arrived, not while it is still moving there.
  // - gap_frames: a recognised hold goes on through up to this many frames that break the pose
  //   or the stillness (a jolt of the tracked hand, an elbow angle that flickers under T_ea): the
  //   one point is not reported as two.
  // - one_arm: a hold is not recognised while the other arm is in the pose too. A point is one
  //   arm's; both arms held out alike (stretching, "stop", HuPBA's other gestures) point at no
  //   one place. A hold already recognised is not taken back.
  // - from_rest_frames: the pointing hand was at rest (within rest_m of its hip) at most this many
  //   frames before the hold began. A point is a movement made for the robot: the arm comes up
  //   from the side (or from a wave, which passes by the side on its way down) and holds. An arm
  //   that arrives in eq. 8's pose from elsewhere (carrying, reaching, the follow-through of a
  //   throw, a hand put out to sit down) did not set out to point.
  // - other_rest_m: the hold is recognised only while the other hand rests within this distance
  //   of its own hip (or is not tracked). Someone who points lets the other arm hang (HuPBA's
  //   pointers: 0.12-0.17 m); carrying, pushing, pulling, picking up and sitting down keep both
  //   hands busy. Stronger than one_arm, which only refuses both arms in the pose.
  // - still_m: the hold is recognised only once the body has stood still: the midpoint of the
  //   shoulders moved at most this far across the floor (the sensor's x and z) over the last
  //   still_frames frames, the hold's included. People stand still to point, and carrying,
  //   walking, sitting down, standing up and picking up move the whole body (UTKinect's false
  //   points: 0.35 m median over the 2 s before the hold; HuPBA's and the TestSequences'
  //   pointers at most 0.084 m, median 0.015). A person who walks up and points is recognised
  //   once still_frames have passed since they stopped, if they still hold the point. Frames
  //   without both shoulders tracked give no sample (none at all: nothing seen against it).
  // - rest_m: what "at rest" is for both. A hanging arm puts the hand 0.1-0.2 m from the hip
  //   joint (the Kinect hip is the top of the thigh; the wrist hangs about there), so 0.25 m
  //   leaves room for a bent elbow or a hand on the thigh.
  float min_elevation_deg = 0.0f;
  float hold_radius_m = 0.0f;
  int gap_frames = 0;
  bool one_arm = false;
  int from_rest_frames = 0;
  float other_rest_m = 0.0f;
  float still_m = 0.0f;
  int still_frames = 60;  // 2 s at the 30 Hz the readers and the sensor give
  float rest_m = 0.25f;
};

struct GestureParams {
  WaveParams wave;
  FaceParams face;
  HeadParams nod, negate;
  PointParams point;
  int max_gap_frames = 15;  // a longer loss of tracking restarts the DTW (frames)
  // A match beginning within this many frames of the previous one of the same recogniser
  // continues that gesture (frames; not in the paper: its DTW stops at the first match).
  int merge_gap_frames = 10;
  std::string provenance;  // what it was trained on, by which command
};

// Reads a parameter file and builds the models from their sources (paths relative to the file).
Status ReadGestureParams(const std::string& path, GestureParams* out);
// Writes `p`; a model with a source is written as its source, otherwise inline.
Status WriteGestureParams(const std::string& path, const GestureParams& p);

// The models, built from recordings.
Status BuildWaveModel(const ModelSource& src, bool normalize, std::vector<dtw::Feature>* out);
Status LoadFaceAngles(const ModelSource& src, std::vector<kinect::FaceAngles>* out);
// Eq. 1 over a face recording: its samples for F and D.
std::vector<dtw::Feature> FaceModel(const std::vector<kinect::FaceAngles>& faces,
                                    const FaceParams& p);

}  // namespace deixis::gestures
