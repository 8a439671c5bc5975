// Offline evaluation and training of the gesture recognisers (paper section 3.1): the recognisers
// of operators/dtw_bank run over labelled recordings; the paper's grid search with
// leave-one-subject-out cross-validation chooses their parameters.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "deploy/evaluation/metrics.h"
#include "operators/datasets/datasets.h"
#include "operators/gestures/features.h"
#include "operators/gestures/gesture_bank.h"
#include "operators/gestures/gesture_params.h"
#include "operators/gestures/point_detector.h"

namespace deixis::eval {

inline constexpr int kGestures = 4;  // wave, nod, negate, point_at (ingest::Gesture order)

// A sequence with its per-frame features computed once.
struct PreparedSequence {
  std::string dataset, name, subject;
  std::string fold;  // ingest::Sequence::fold; empty: the subject
  int frames = 0;
  std::vector<gestures::ArmInput> left, right;
  std::vector<kinect::FaceAngles> face;
  std::vector<std::array<float, 3>> head;  // valid (0/1), pitch, tilt of the head joint
  std::vector<features::BodyAxes> body;
  std::vector<Span> other_activity;  // ingest::Sequence::other_activity
  std::array<std::vector<Span>, kGestures> truth;
  std::array<bool, kGestures> unscored{};  // labels known to be broken or absent: not scored
  bool clip = false;                       // a segmented clip: scored per clip
};

// The counts of gesture g in one sequence: by overlap for streams, per clip for clips.
Counts CountsFor(const PreparedSequence& s, int g, const std::vector<Span>& detected,
                 double min_overlap);
// `normalize_wave`: δw divided by the arm length (must match the parameters used with it).
PreparedSequence Prepare(const ingest::Sequence& s, bool normalize_wave = false);

// The reference recordings the models are built from.
struct ModelSources {
  std::vector<dtw::Feature> wave;               // (δw, θw) of the right arm, every frame
  std::vector<kinect::FaceAngles> nod, negate;  // face angles, every frame
  std::string wave_path, nod_path, negate_path;
};
// From a folder in the layout of ../shared/data/hr2i_extras (HelloModel/, YesFacialModel/,
// NoFacialModel/).
Status LoadModelSources(const std::string& dir, ModelSources* out, bool normalize_wave = false);
// The face features of eq. 1 for every frame (valid only on sampled frames with a face).
void FaceSamples(const std::vector<kinect::FaceAngles>& faces, const gestures::FaceParams& p,
                 std::vector<gestures::FrameInput>* frames);

// Detections per gesture over one sequence with `p` (point_at: each whole hold).
// `announced` (optional): per detection, the frame at which it was first reported.
std::array<std::vector<Span>, kGestures> Detect(
    const PreparedSequence& s, const gestures::GestureParams& p,
    std::array<std::vector<int>, kGestures>* announced = nullptr);

struct Grid {
  std::vector<float> mu_wave, alpha, mu_face, threshold_deg;
  std::vector<int> every_f;
  std::vector<float> min_hand_hip_m, min_elbow_rad;
  std::vector<int> point_frames;
  // PointParams' additions to eq. 8 (0: off): min_elevation_deg, hold_radius_m, gap_frames
  std::vector<float> point_elevation_deg, point_hold_radius_m;
  std::vector<int> point_gap_frames, point_one_arm;
  // The cues of a point made on purpose (PointParams::from_rest_frames, other_rest_m, still_m;
  // 0: off; still_frames goes with still_m)
  std::vector<int> point_from_rest_frames, point_still_frames;
  std::vector<float> point_other_rest_m, point_still_m;
  // face method "swings" (nod and negate chosen separately)
  std::vector<float> swing_amplitude_deg, swing_dominance;
  std::vector<std::string> nod_signal;  // HeadParams::signal values tried for the nod
  std::vector<int> swing_min, swing_max_frames, swing_median, nod_swing_median;
  // wave method "swings" (wave_swings.h)
  std::vector<float> wave_amplitude_m, wave_min_height_m, wave_dominance, wave_arc_min_height_m,
      wave_forward_dominance, wave_arc_dominance, wave_sweep_min_height_m, wave_sweep_dominance,
      wave_retrace, wave_continue_factor, wave_mirror_min_height_m, wave_other_hand_max;
  std::vector<int> wave_min_swings, wave_max_swing_frames, wave_odd_swings, wave_lowered_ends,
      wave_motion_bounds;
};
// The ranges of paper 3.1.1 (T_d: its "step 0.5" is read as 0.05; F_p, not given, 5..30 step 5),
// with the two μ ranges extended downwards (see the .cc), plus the ranges of the head-swing method.
Grid PaperGrid();
// Overrides one range: "mu_wave=6.75:9.5:0.25" (from:to:step) or "every_f=4" (a single value).
Status OverrideGrid(const std::string& spec, Grid* g);
size_t GridSize(const Grid& g);

// Scores of one gesture over a set of subjects: per subject, then mean and std across them.
struct GestureScores {
  std::vector<std::string> subjects;
  std::vector<double> f1_at_04, jaccard_at_7;  // per subject
  std::vector<std::string> sequences;
  std::vector<double> seq_f1_at_04, seq_jaccard_at_7;        // per sequence
  std::vector<double> overlaps, dncs;                        // curve abscissae
  std::vector<std::vector<double>> f1_curve, jaccard_curve;  // [subject][point]
};

struct Summary {
  double mean = 0, std = 0;
};
Summary MeanStd(const std::vector<double>& v);  // NaNs left out; sample std

// False alarms: detections whose middle frame lies in a stretch of other activity
// (PreparedSequence::other_activity), per sequence. Issue #12's false alarms are the waves, nods
// and negates; the points are counted beside them (a false point sends the robot off).
struct FalseAlarmRow {
  std::string dataset, subject, sequence;
  double minutes = 0;                  // of other activity (frames at 30 Hz)
  std::array<int, kGestures> count{};  // wave, nod, negate, point_at
};

// A labelled gesture found in a stream: how long after its labelled start it was announced (the
// recogniser's first event: eq. 5 for DTW, the second swing, the F_p-th still frame), and its
// labelled length.
struct Announcement {
  std::string dataset;
  int gesture;
  double after_start_s, duration_s;
};

struct EvalReport {
  std::array<GestureScores, kGestures> gestures;
  std::vector<FalseAlarmRow> false_alarms;
  std::vector<Announcement> announced;
};

// One dataset's share of a report: per gesture, mean ± std over its subjects, and its false alarms.
struct DatasetSummary {
  std::string dataset;
  int subjects = 0;
  std::array<Summary, kGestures> f1, jaccard;  // NaN mean: not labelled there
  double other_minutes = 0;
  std::array<int, kGestures> false_alarms{};  // wave, nod, negate, point_at
  std::array<double, kGestures> announced_median_s{std::nan(""), std::nan(""), std::nan(""),
                                                   std::nan("")};
  std::array<int, kGestures> announced_n{};
  double FalseAlarmsPerMinute() const {
    return other_minutes > 0 ? (false_alarms[0] + false_alarms[1] + false_alarms[2]) / other_minutes
                             : std::nan("");
  }
  double FalsePointsPerMinute() const {
    return other_minutes > 0 ? false_alarms[3] / other_minutes : std::nan("");
  }
};
// The datasets in the order their subjects first appear (a subject's dataset is its prefix before
// '/'), then "all" over every subject.
std::vector<DatasetSummary> ByDataset(const EvalReport& r);
// The false alarms of `s` (wave, nod, negate, point_at) among `detected`.
std::array<int, kGestures> FalseAlarms(const PreparedSequence& s,
                                       const std::array<std::vector<Span>, kGestures>& detected);

// What leave-one-subject-out leaves out with `s`: its fold, else its subject.
inline const std::string& FoldOf(const PreparedSequence& s) {
  return s.fold.empty() ? s.subject : s.fold;
}

// Scores fixed parameters on `seqs` (each sequence scored with `params(FoldOf(sequence))`, the
// parameters chosen without its fold in LOSOCV; eval gives one set for all).
EvalReport Score(
    const std::vector<PreparedSequence>& seqs,
    const std::function<const gestures::GestureParams&(const std::string& subject)>& params);

struct TrainOptions {
  Grid grid = PaperGrid();
  std::string face_method = "paper";  // or "swings"
  bool normalize_wave = false;        // the sequences must have been prepared the same way
  std::string wave_method = "dtw";    // or "swings"
  bool cross_validate = true;
  // How a fold picks its configuration: "best" (the paper), "plateau" (the best mean F1 over the
  // configuration and its neighbours in the grid; see Choose in the .cc) or "nested" (per gesture,
  // whichever of the two an inner leave-one-subject-out on the fold's own subjects prefers;
  // ChooseNested). `deixis train` uses "nested".
  std::string select = "best";
  // How a tie of the best F1 is broken: "centre" (the configuration furthest inside the region of
  // the grid that ties; BreakTie in the .cc) or "jaccard" (the best mean Jaccard; until
  // 2026-12-19).
  std::string tie = "centre";
  std::function<void(const std::string&)> progress;  // one line at a time
};

struct FoldChoice {
  std::string left_out;
  gestures::GestureParams params;
};

struct TrainResult {
  gestures::GestureParams params;  // chosen on every subject: what a profile uses
  std::vector<FoldChoice> folds;   // chosen without each subject
  EvalReport losocv;               // each subject scored with its fold's parameters
  double seconds = 0;
  size_t configurations = 0;
};

// A fold's choice among configurations c of a grid with ranges `dims` (outermost first, the
// innermost varying fastest), given each one's deciding score, F1 and mean Jaccard: the best
// `decide`; on a tie, with `tie` "centre", the configuration furthest inside the tied region (the
// sum over ranges of the steps it can go both ways staying tied), then the best F1, then the best
// Jaccard, then the first; with "jaccard" (or `dims` not matching) the margin is skipped.
// `low_first` >= 0: before all that, the lowest tied value of that range (the nod's amplitude).
size_t BreakTie(const std::vector<double>& decide, const std::vector<double>& f1s,
                const std::vector<double>& js, const std::vector<size_t>& dims,
                const std::string& tie, int low_first = -1);

Status Train(const std::vector<PreparedSequence>& seqs, const ModelSources& models,
             const TrainOptions& opt, TrainResult* out);

}  // namespace deixis::eval
