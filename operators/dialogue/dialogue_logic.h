// The interaction's state machine (paper 2.1.5 and 2.2) as plain logic: what the robot says and
// does in answer to gestures, object candidates and yes/no answers, and when it gives up.
//
// States and transitions (deixis describe prints the same table from kTransitions):
//  idle       --wave-->                 idle        wave back, greet
//  idle       --point_at(target)-->     searching   "let me see", drive towards the target
//  idle       --point_at, not engaged-> asking      "shall I look over there?" (engaged_ns)
//  asking     --yes, to look there-->   searching   "let me see", drive towards the target
//  asking     --no, to look there-->    idle        "all right"
//  asking     --timeout, not to look--> idle        (nothing decided: the point was nobody's)
//  searching  --candidates: 0-->        idle        "I see nothing there" (Decision NoObject)
//  searching  --candidates: 1-->        delivering  get off, walk to it, show it (Decision Chosen)
//  searching  --candidates: 2 or 3-->   asking      ask about one candidate
//  searching  --timeout-->              idle        "I cannot see there" (Decision NoObject)
//  asking     --yes-->                  delivering  that candidate (Decision Chosen)
//  asking     --no, one left-->         delivering  the remaining one (Decision Chosen)
//  asking     --no, two left-->         asking      ask about another
//  asking     --question spoken-->      asking      the answer timeout starts
//  asking     --timeout, first time-->  asking      ask again
//  asking     --timeout, second time--> idle        apologise (Decision GaveUp)
//  asking     --yes/no begun before--> asking      ignored (begun before the question was put)
//  delivering --done-->                 idle
//  idle       --yes/no, not asked-->    idle        acknowledge ("Yes, understood.")
//  searching  --sensor restarted-->     idle        "I lost sight of you" (Decision GaveUp)
//  asking     --sensor restarted-->     idle        "I lost sight of you" (GaveUp; not confirming)
// A restarted sensor process (its streams begin again: the person, the scene, even the room may be
// others) ends a search or a question: a yes or no from the new stream must not answer the old
// question. A delivery under way goes on: the object was chosen and the robot knows where it is.
// A question is "is it the biggest one?" when the largest silhouette (Candidate::size) exceeds
// every other by `biggest_ratio`, otherwise about the position as the user sees it ("is it the one
// on your right?": the user faces the sensor, so their right is the sensor's +x).
//
// Engaged (not in the paper, whose robot drives off at any point): the robot acts on a point at
// once within `engaged_ns` of a wave it answered or of the end of the last exchange (an object
// shown, nothing found, a question given up). A point made when nobody has the robot's attention
// is first confirmed ("Shall I look over there?", answered by nod, shake or voice): a person who
// carries, sits down or picks something up holds an arm out as a point does (docs/results.md:
// 0.61 such points a minute of UTKinect's other activity with the shipped detector, held out),
// and each would otherwise send the robot across the room. A real point without a wave costs one
// nod. `engaged_ns` 0: every point is acted on at once (the paper).
//
// An answer begun before its question (not in the paper): a nod or shake whose first frame is
// more than `answer_lead_ns` older than the question is ignored. In the simulated user test a
// nod-like motion of the head during the point (frames 176-241, the question put at frame 211)
// was announced after the question was put and answered it: the wrong object was shown.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "operators/robot/robot.h"

namespace deixis::dialogue {

enum class State { kIdle, kSearching, kAsking, kDelivering };
const char* StateName(State s);

struct Candidate {
  Eigen::Vector3f centroid{0, 0, 0};
  float size = 0;  // m², what "the biggest?" compares: the silhouette (ObjectCandidate.view_area)
};

// The commands it issues are the robot's (operators/robot/robot.h).
using robot::Command;

struct Question {
  enum class Kind { kBiggest, kRelative, kConfirm } kind;
  int candidate;  // index into the candidates (kConfirm: -1)
  int attempt;    // 1, then 2 when repeated after a timeout
  std::string text;
  Eigen::Vector3f about{0, 0, 0};  // that candidate's centroid (kConfirm: the pointed location)
};

struct Decision {
  enum class Outcome { kChosen, kNoObject, kGaveUp } outcome;
  int candidate = -1;
  Eigen::Vector3f object{0, 0, 0};
};

struct Output {
  std::vector<Command> commands;
  std::optional<Question> question;
  std::optional<Decision> decision;
  bool ignored = false;  // OnAnswer: the answer began before its question (nothing else done)
};

struct Params {
  float biggest_ratio = 1.5f;  // sizes "clearly differ" beyond this ratio
  int64_t answer_timeout_ns = 8'000'000'000;
  int64_t search_timeout_ns =
      10'000'000'000;               // no candidates this long after a point: nothing seen
  float approach_m = 0.6f;          // the base stops this far short of the target
  bool acknowledge_unasked = true;  // a yes/no while idle is acknowledged (the paper's user test
                                    // timed the answer to nods and shakes made after the task)
  int64_t engaged_ns = 0;  // a point later than this after a wave or an exchange is confirmed
  // How long before the question was put an answer may have begun and still be its answer: the
  // clocks of the sensor's host and the dialogue's may differ a little, and a recogniser's begin
  // is where the motion set off, within a few frames. Negative: no test (every answer counts).
  int64_t answer_lead_ns = 500'000'000;
};

struct Transition {
  State from;
  const char* event;
  State to;
  const char* does;
};
extern const std::vector<Transition> kTransitions;

class Dialogue {
 public:
  explicit Dialogue(const Params& p) : p_(p) {}
  State state() const { return state_; }

  Output OnWave(int64_t now_ns = 0);
  // A point_at with its floor target (nullopt: no target could be computed).
  Output OnPoint(const std::optional<Eigen::Vector3f>& target, const Eigen::Vector3f& robot,
                 int64_t now_ns = 0);
  // The objects found around `searched` (nullopt: unknown, taken as the current search's). The
  // candidates and the target travel on two topics, and nothing orders two topics (across
  // processes or hosts, or an operator run inline by the one that published the target): when
  // they come while idle they are kept, and a point at the same target within the search timeout
  // uses them at once. Candidates for another target than the one searched are ignored.
  Output OnCandidates(const std::vector<Candidate>& c, int64_t now_ns,
                      const std::optional<Eigen::Vector3f>& searched = std::nullopt);
  // A yes or no. `begun_ns` (optional, -1: unknown) is when the answer began: a nod or shake that
  // began before the question was put (less `answer_lead_ns`) answers something else, and is
  // ignored (Output::ignored): a person who looks down at the object and back while pointing,
  // or whose shake answered the question before, has not answered this one.
  Output OnAnswer(bool yes, int64_t now_ns, int64_t begun_ns = -1);
  // The robot has finished saying the question (it may have been busy driving): the user's time to
  // answer starts now. Until then the timeout waits (at most four times as long, for a robot that
  // never reports).
  void OnQuestionSpoken(int64_t now_ns);
  Output OnTime(int64_t now_ns);           // handles the answer timeout
  Output OnDelivered(int64_t now_ns = 0);  // the robot has shown the object
  Output OnSensorRestart();                // the sensor side's streams began again
  int64_t deadline_ns() const {
    if (state_ == State::kSearching) return searched_at_ + p_.search_timeout_ns;
    if (state_ != State::kAsking) return -1;
    return spoken_ ? asked_at_ + p_.answer_timeout_ns : asked_at_ + 4 * p_.answer_timeout_ns;
  }

 private:
  Output Ask(int attempt, int64_t now_ns);
  Output AskToLook(int attempt, int64_t now_ns);
  Output Put(const Question& q, int64_t now_ns);  // says it, and waits for the answer
  bool Confirming() const {
    return state_ == State::kAsking && asking_ && asking_->kind == Question::Kind::kConfirm;
  }
  Output Search(const Eigen::Vector3f& target, const Eigen::Vector3f& robot, int64_t now_ns,
                bool any_age);
  Output Choose(int candidate);
  void EndExchange(int64_t now_ns) { engaged_at_ = now_ns; }
  bool Engaged(int64_t now_ns) const {
    return p_.engaged_ns <= 0 || (engaged_at_ && now_ns - *engaged_at_ <= p_.engaged_ns);
  }
  State state_ = State::kIdle;
  Params p_;
  std::vector<Candidate> cand_;
  std::vector<bool> alive_;
  std::optional<Question> asking_;
  int64_t asked_at_ = 0, searched_at_ = 0;
  int64_t put_at_ = 0;  // when the question under way was first put (its first attempt)
  bool spoken_ = false;
  std::optional<Eigen::Vector3f> target_;  // of the search under way, or of the point confirmed
  Eigen::Vector3f robot_{0, 0, 0};         // where the robot was when the point came
  std::optional<int64_t> engaged_at_;      // the last wave answered, or the end of an exchange
  struct Early {
    Eigen::Vector3f target;
    std::vector<Candidate> candidates;
    int64_t at;
  };
  std::optional<Early> early_;  // candidates that came before their target
};

}  // namespace deixis::dialogue
