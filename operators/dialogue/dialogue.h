// dialogue: the interaction's state machine (dialogue_logic.h) in the graph.
//
// Inputs
//   gestures  GestureEvent      wave, nod (yes), negate (no) from dtw_bank
//   targets   PointingTarget    a point_at's floor location (pointing_estimator)
//   objects   ObjectCandidates  what is near it (cluster_segmenter)
//   status    RobotStatus       the robot's progress (actuation); a back edge of the loop
//   answers   Answer            spoken yes/no (speech_input); whichever of a nod/shake and a spoken
//                               answer comes first answers the question
// Outputs
//   commands   RobotCommand  what the robot is to say and do
//   questions  Question      yes/no questions asked
//   decisions  Decision      the object chosen, none there, or given up
// Parameters: the fields of `Options` below, declared once with their ranges and docs in
// dialogue.cc (deixis describe, docs/operators.md).
// A sequence number that does not grow on gestures, targets or objects means the sensor side
// started again: a search or a question under way is given up (dialogue_logic.h), with a health
// event.
#pragma once

#include "graph/operator.h"
#include "operators/dialogue/dialogue_logic.h"

namespace deixis::ops {

class DialogueOp final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::GestureEvent> kGestures{"gestures", "wave, nod, negate"};
  static constexpr graph::Input<msg::PointingTarget> kTargets{"targets", "pointed locations"};
  static constexpr graph::Input<msg::ObjectCandidates> kObjects{"objects", "objects near a target"};
  static constexpr graph::Input<msg::RobotStatus> kStatus{"status", "robot progress"};
  static constexpr graph::Input<msg::Answer> kAnswers{"answers", "spoken yes/no answers"};
  static constexpr graph::Output<msg::RobotCommand> kCommands{"commands", "robot commands"};
  static constexpr graph::Output<msg::Question> kQuestions{"questions", "questions asked"};
  static constexpr graph::Output<msg::Decision> kDecisions{"decisions", "what was decided"};
  struct Options {
    double biggest_ratio = 1.5;
    double answer_timeout_s = 8.0;
    double search_timeout_s = 10.0;
    double approach_m = 0.6;
    bool acknowledge_unasked = true;
    double engaged_s = 0;
    double answer_lead_s = 0.5;
  };
  static graph::Contract GetContract();

  explicit DialogueOp(const graph::Params& p);
  Status Process(graph::Context& ctx) override;
  Status OnTimer(graph::Context& ctx) override;

 private:
  void Emit(graph::Context& ctx, const dialogue::Output& o, int64_t stamp);
  dialogue::Dialogue d_;
  uint32_t next_id_ = 1, question_id_ = 0, show_id_ = 0;
  uint32_t question_say_id_ = 0;  // the Say that asks the current question
  int64_t scheduled_ = -1;        // the answer deadline a timer is set for
  // The sensor side's streams (gestures, targets, objects): the last sequence number seen on each.
  // One that does not grow means its process started again (sequence numbers count from 0 per run).
  uint64_t last_seq_[3] = {0, 0, 0};
  bool seen_[3] = {false, false, false};
};

}  // namespace deixis::ops
