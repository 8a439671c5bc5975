// Scoring one simulated user test (the paper's section 3.3, Tables 2 and 3) from what the graph
// published: the simulator's ground truth (TruthEvent), the recognised gestures, the pointed
// location, the candidates, the decision and the robot's commands and progress. Plain logic: the
// command line fills an Episode from taps on the topics, tests fill it by hand.
//
// Definitions (the paper's, made exact):
// - A performed gesture is recognised when an event of its kind ends within [begin, end + 2 s] of
//   its labelled interval (one event per gesture).
// - Response time: from the gesture's end (dynamic gestures) or start (pointing, as the paper times
//   static gestures) to the start of the robot's response: the first command the dialogue issued
//   at or after the recognition, started by the robot, plus the compute measured between the two
//   (on the virtual clock of `--fast` and simulate, compute takes no clock time).
// - A voiced answer: from the end of the utterance to the robot's response, with the speech
//   recogniser's measured compute. Negative when the robot starts answering
//   before the user has finished (the DTW announces a wave at its first matching frame).
// - Object detection time: from the pointed location to the candidates (measured compute, ms).
// - Success: the robot shows an object within 0.15 m of the one meant. Failures by cause, the first
//   that applies: point not recognised; wrong pointed location (no target, or farther than
//   `radius_m` from the object); object not detected or wrong object detected (no candidate
//   within 0.15 m of it); disambiguation failure (a wrong choice, or given up); navigation error
//   (the robot did not complete showing it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace deixis::eval {

enum class GKind { kWave = 0, kNod = 1, kNegate = 2, kPointAt = 3 };  // msg::GestureKind's order
const char* GKindName(GKind k);

struct Episode {
  struct TruthGesture {
    GKind kind;
    int64_t begin_ns, end_ns;
    uint32_t answer_to = 0;
  };
  struct Utterance {
    bool yes;
    int64_t begin_ns, end_ns;
    double wall_s = 0;  // when it was heard (steady clock)
  };
  struct Recognised {
    GKind kind;
    int64_t at_ns;  // when it was published
    double wall_s;  // steady-clock time of the tap (for measured compute)
  };
  struct Command {
    uint32_t id;
    int action;  // msg::RobotAction
    int64_t at_ns;
    double wall_s;
  };
  struct Target {
    bool ok;
    Eigen::Vector3f point;
    int64_t at_ns;
    double wall_s;
  };
  struct Candidates {
    std::vector<Eigen::Vector3f> centroids;
    int64_t at_ns;
    double wall_s;
  };
  struct Decision {
    int outcome;  // msg::DecisionOutcome: 0 chosen, 1 no object, 2 gave up
    Eigen::Vector3f object;
    int64_t at_ns;
  };
  struct Answer {
    int value;  // msg::AnswerValue: 0 no, 1 yes, 2 unknown
    int64_t at_ns;
    double wall_s = 0;
  };

  std::vector<Eigen::Vector3f> objects;
  int meant = -1;
  std::vector<TruthGesture> truth;
  std::vector<Utterance> utterances;
  std::vector<Recognised> recognised;
  std::vector<Command> commands;
  std::map<uint32_t, int64_t> started_ns;    // command id -> the robot started it
  std::map<uint32_t, int64_t> completed_ns;  // command id -> the robot completed it
  std::vector<Target> targets;
  std::vector<Candidates> candidates;
  std::vector<Decision> decisions;
  std::vector<Answer> spoken;
};

struct GestureOutcome {
  GKind kind = GKind::kWave;
  bool recognised = false;
  std::optional<double> response_s;  // recognised and answered by the robot
  bool is_answer = false;
};

struct EpisodeScore {
  std::vector<GestureOutcome> gestures;
  int utterances = 0, utterances_understood = 0;  // voiced answers, and those recognised right
  std::vector<double> voice_response_s;
  int false_gestures = 0;                    // recognised with nothing of that kind performed
  std::map<std::string, int> false_by_kind;  // the same by GKindName
  bool attempted = false;                    // a point was performed
  bool success = false;
  std::string failure;                     // empty on success
  std::optional<double> pointing_error_m;  // floor distance, target to the object meant
  std::optional<double> detection_ms;      // pointed location -> candidates, measured
};

EpisodeScore ScoreEpisode(const Episode& e, float radius_m = 0.55f);

// The failure causes, in Table 3's order.
const std::vector<std::string>& FailureCauses();

}  // namespace deixis::eval
