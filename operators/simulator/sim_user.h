// The simulated user's mind: what they do in reaction to the robot (plain logic, on seconds from
// the start of the run). They answer a question truthfully once the robot has finished asking it,
// after a reaction time, with a nod or a head shake (or by voice, or not at all, as the scenario
// says); and once the robot has done what it decided (or given up), they go on with the rest of
// the screenplay (the paper's "facial gestures at the end of the test").
//
// Which object does a question mean? The dialogue's Question names its candidate by the centroid
// the robot saw; the user takes it to mean the real object nearest to it, and says yes exactly
// when that is the one they pointed at.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "operators/simulator/sim_body.h"

namespace deixis::sim {

enum class AnswerBy { kGesture, kVoice, kNone };

struct Reaction {
  enum class Kind { kGesture, kVoice } kind;
  double at_s = 0;         // when the user starts
  Gesture gesture;         // kGesture: nod or shake (start_s = at_s), or a screenplay step
  bool yes = false;        // an answer's value
  uint32_t answer_to = 0;  // the question answered (0: not an answer)
};

struct UserParams {
  AnswerBy answers = AnswerBy::kGesture;
  double reaction_s = 0.8;  // mean delay from the end of the question to the answer
  double reaction_sd_s = 0.25;
  // When the robot does not finish a task (a missed point, a search that found nothing), the user
  // goes on once robot and user have both been still this long after the scripted steps...
  double idle_s = 8;
  double done_timeout_s = 120;  // ...and at the latest this long after the last scripted step
};

class SimUser {
 public:
  // `objects`: the real objects' floor positions; `after_done`: screenplay steps whose start_s
  // counts from the end of the robot's task.
  SimUser(const UserParams& p, std::vector<Eigen::Vector3f> objects,
          std::vector<Gesture> after_done, double last_scripted_end_s, uint64_t seed);

  void SetMeant(int object) { meant_ = object; }
  int meant() const { return meant_; }

  // A question and the robot's commands, in either order: the question is heard when the robot
  // has finished saying it (a Say whose text ends with the question's).
  void OnQuestion(uint32_t id, const Eigen::Vector3f& about, const std::string& text, double now_s);
  void OnCommand(uint32_t id, bool is_say, const std::string& text, double now_s);
  // The robot's progress: a command finished (completed, refused, failed).
  void OnCommandFinished(uint32_t id, double now_s);
  void OnDecision(double now_s);
  // The user is busy with a gesture or utterance until `s`.
  void BusyUntil(double s) { own_end_s_ = std::max(own_end_s_, s); }
  // Everything the user starts by now_s, in order.
  std::vector<Reaction> Due(double now_s);
  // Nothing more will come from the user after `s` (seconds), or nullopt while something may.
  std::optional<double> QuietAfter() const;

 private:
  void Done(double now_s);
  UserParams p_;
  std::vector<Eigen::Vector3f> objects_;
  std::vector<Gesture> after_done_;
  double last_scripted_end_s_;
  std::mt19937_64 rng_;
  int meant_ = -1;
  struct Pending {
    uint32_t id;
    Eigen::Vector3f about;
    std::string text;
    uint32_t say_id = 0;  // the robot's Say of it
  };
  std::optional<Pending> question_;
  std::vector<uint32_t> busy_;  // robot commands issued and not yet finished
  std::vector<std::pair<uint32_t, std::string>> says_;  // Says not yet finished
  bool decided_ = false, done_ = false;
  double done_at_ = -1;
  std::vector<Reaction> due_;  // scheduled, not yet released
  double robot_active_s_ = 0;  // the robot's last command or completion
  double own_end_s_ = 0;
};

}  // namespace deixis::sim
