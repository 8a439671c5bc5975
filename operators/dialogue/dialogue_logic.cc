#include "operators/dialogue/dialogue_logic.h"

#include <algorithm>

namespace deixis::dialogue {

namespace {
// Candidates searched around a target this close to the pointed one are its (m): the segmenter
// copies the target it was given.
constexpr float kSameTargetM = 0.01f;
}  // namespace

const char* StateName(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kSearching:
      return "searching";
    case State::kAsking:
      return "asking";
    case State::kDelivering:
      return "delivering";
  }
  return "?";
}

const std::vector<Transition> kTransitions = {
    {State::kIdle, "wave", State::kIdle, "wave back, greet"},
    {State::kIdle, "point_at(target)", State::kSearching,
     "say 'let me see', drive towards the target"},
    {State::kIdle, "point_at, not engaged", State::kAsking, "ask 'shall I look over there?'"},
    {State::kAsking, "yes, to look there", State::kSearching,
     "say 'let me see', drive towards the target"},
    {State::kAsking, "no, to look there", State::kIdle, "say 'all right'"},
    {State::kAsking, "timeout, not to look", State::kIdle, "nothing (the point was nobody's)"},
    {State::kSearching, "candidates: 0", State::kIdle, "say there is nothing there (NoObject)"},
    {State::kSearching, "candidates: 1", State::kDelivering,
     "get off, walk to it, show it (Chosen)"},
    {State::kSearching, "candidates: 2 or 3", State::kAsking, "ask about one candidate"},
    {State::kSearching, "timeout", State::kIdle, "say it cannot see there (NoObject)"},
    {State::kAsking, "yes", State::kDelivering, "that candidate (Chosen)"},
    {State::kAsking, "no, one left", State::kDelivering, "the remaining one (Chosen)"},
    {State::kAsking, "no, two left", State::kAsking, "ask about another"},
    {State::kAsking, "question spoken", State::kAsking, "start the answer timeout"},
    {State::kAsking, "timeout, first", State::kAsking, "ask again"},
    {State::kAsking, "timeout, second", State::kIdle, "apologise (GaveUp)"},
    {State::kAsking, "yes/no begun before", State::kAsking,
     "ignore it (it answers something else)"},
    {State::kDelivering, "done", State::kIdle, ""},
    {State::kIdle, "yes/no, not asked", State::kIdle, "acknowledge it"},
    {State::kSearching, "sensor restarted", State::kIdle, "say it lost sight of the user (GaveUp)"},
    {State::kAsking, "sensor restarted", State::kIdle,
     "say it lost sight of the user (GaveUp, unless confirming a point)"},
};

Output Dialogue::OnSensorRestart() {
  early_.reset();       // the old stream's
  engaged_at_.reset();  // the person may be another
  if (state_ != State::kSearching && state_ != State::kAsking) return {};
  Output o;
  if (!Confirming()) o.decision = Decision{Decision::Outcome::kGaveUp};
  o.commands.push_back(
      {Command::Kind::kSay, "Sorry, I lost sight of you. Please show me again.", {}});
  state_ = State::kIdle;
  asking_.reset();
  cand_.clear();
  alive_.clear();
  return o;
}

Output Dialogue::OnWave(int64_t now_ns) {
  engaged_at_ = now_ns;
  Output o;
  o.commands.push_back({Command::Kind::kWaveBack, "", {}});
  o.commands.push_back({Command::Kind::kSay, "Hello! Nice to see you.", {}});
  return o;
}

Output Dialogue::OnPoint(const std::optional<Eigen::Vector3f>& target, const Eigen::Vector3f& robot,
                         int64_t now_ns) {
  Output o;
  if (state_ != State::kIdle) return o;  // one request at a time
  const bool engaged = Engaged(now_ns);
  if (!target) {
    if (engaged)  // else nobody may have been pointing: say nothing
      o.commands.push_back(
          {Command::Kind::kSay, "Sorry, I could not tell where you are pointing.", {}});
    return o;
  }
  if (!engaged) {
    target_ = *target;
    robot_ = robot;
    return AskToLook(1, now_ns);
  }
  return Search(*target, robot, now_ns, false);
}

Output Dialogue::AskToLook(int attempt, int64_t now_ns) {
  return Put({Question::Kind::kConfirm, -1, attempt, "Shall I look over there?", *target_}, now_ns);
}

Output Dialogue::Put(const Question& q, int64_t now_ns) {
  Output o;
  o.question = q;
  o.commands.push_back(
      {Command::Kind::kSay, q.attempt > 1 ? "Sorry, once more: " + q.text : q.text, {}});
  asking_ = q;
  asked_at_ = now_ns;
  if (q.attempt <= 1) put_at_ = now_ns;
  spoken_ = false;
  state_ = State::kAsking;
  return o;
}

// `any_age`: candidates kept while the point was being confirmed are the scene's as it is (the
// robot has not moved), however long the answer took.
Output Dialogue::Search(const Eigen::Vector3f& target, const Eigen::Vector3f& robot, int64_t now_ns,
                        bool any_age) {
  Output o;
  Eigen::Vector3f d = target - robot;
  d.y() = 0;
  const float len = d.norm();
  const Eigen::Vector3f goal =
      len > p_.approach_m ? Eigen::Vector3f(robot + d * ((len - p_.approach_m) / len)) : robot;
  o.commands.push_back({Command::Kind::kSay, "Let me see.", {}});
  o.commands.push_back({Command::Kind::kDriveTo, "", goal});
  state_ = State::kSearching;
  searched_at_ = now_ns;
  target_ = target;
  if (early_ && (early_->target - target).norm() < kSameTargetM &&
      (any_age || now_ns - early_->at <= p_.search_timeout_ns)) {
    const std::vector<Candidate> c = std::move(early_->candidates);
    early_.reset();
    Output then = OnCandidates(c, now_ns);
    o.commands.insert(o.commands.end(), then.commands.begin(), then.commands.end());
    o.question = then.question;
    o.decision = then.decision;
  }
  early_.reset();
  return o;
}

Output Dialogue::Choose(int c) {
  Output o;
  o.decision = Decision{Decision::Outcome::kChosen, c, cand_[c].centroid};
  o.commands.push_back({Command::Kind::kSay, "I will show you the object.", {}});
  o.commands.push_back({Command::Kind::kGetOff, "", {}});
  o.commands.push_back({Command::Kind::kWalkTo, "", cand_[c].centroid});
  o.commands.push_back({Command::Kind::kShowObject, "", cand_[c].centroid});
  state_ = State::kDelivering;
  asking_.reset();
  return o;
}

Output Dialogue::OnCandidates(const std::vector<Candidate>& c, int64_t now_ns,
                              const std::optional<Eigen::Vector3f>& searched) {
  Output o;
  if ((state_ == State::kIdle || Confirming()) && searched) {
    early_ = Early{*searched, c, now_ns};
    return o;
  }
  if (state_ != State::kSearching) return o;
  if (searched && target_ && (*searched - *target_).norm() >= kSameTargetM) return o;
  cand_ = c;
  alive_.assign(c.size(), true);
  if (c.empty()) {
    o.decision = Decision{Decision::Outcome::kNoObject};
    o.commands.push_back({Command::Kind::kSay, "I do not see any object there.", {}});
    state_ = State::kIdle;
    EndExchange(now_ns);
    return o;
  }
  if (c.size() == 1) return Choose(0);
  return Ask(1, now_ns);
}

Output Dialogue::Ask(int attempt, int64_t now_ns) {
  std::vector<int> live;
  for (size_t i = 0; i < cand_.size(); ++i)
    if (alive_[i]) live.push_back(static_cast<int>(i));
  Question q;
  q.attempt = attempt;
  if (attempt > 1 && asking_) {
    q = *asking_;
    q.attempt = attempt;
  } else {
    std::sort(live.begin(), live.end(),
              [&](int a, int b) { return cand_[a].size > cand_[b].size; });
    const bool clear = live.size() >= 2 && cand_[live[1]].size > 0 &&
                       cand_[live[0]].size >= p_.biggest_ratio * cand_[live[1]].size;
    if (clear) {
      q = {Question::Kind::kBiggest, live[0], attempt, "Is it the biggest one?"};
    } else {
      // The user's right is the sensor's +x (they face it): the rightmost for them.
      const int right = *std::max_element(live.begin(), live.end(), [&](int a, int b) {
        return cand_[a].centroid.x() < cand_[b].centroid.x();
      });
      q = {Question::Kind::kRelative, right, attempt, "Is it the one on your right?"};
    }
  }
  q.about = cand_[q.candidate].centroid;
  return Put(q, now_ns);
}

Output Dialogue::OnAnswer(bool yes, int64_t now_ns, int64_t begun_ns) {
  if (state_ == State::kAsking && asking_ && begun_ns >= 0 && p_.answer_lead_ns >= 0 &&
      begun_ns < put_at_ - p_.answer_lead_ns) {
    Output o;
    o.ignored = true;
    return o;
  }
  if (state_ == State::kIdle && p_.acknowledge_unasked) {
    Output o;
    o.commands.push_back({Command::Kind::kSay, yes ? "Yes, understood." : "No, understood.", {}});
    return o;
  }
  if (state_ != State::kAsking || !asking_) return {};
  if (Confirming()) {
    asking_.reset();
    if (yes) return Search(*target_, robot_, now_ns, true);
    state_ = State::kIdle;
    Output o;
    o.commands.push_back({Command::Kind::kSay, "All right.", {}});
    return o;
  }
  const int c = asking_->candidate;
  if (yes) return Choose(c);
  alive_[c] = false;
  const auto left = std::count(alive_.begin(), alive_.end(), true);
  if (left == 1)
    return Choose(static_cast<int>(std::find(alive_.begin(), alive_.end(), true) - alive_.begin()));
  asking_.reset();
  return Ask(1, now_ns);
}

void Dialogue::OnQuestionSpoken(int64_t now_ns) {
  if (state_ != State::kAsking || spoken_) return;
  spoken_ = true;
  asked_at_ = now_ns;
}

Output Dialogue::OnTime(int64_t now_ns) {
  if (state_ == State::kSearching && now_ns >= deadline_ns()) {
    Output o;
    o.decision = Decision{Decision::Outcome::kNoObject};
    o.commands.push_back({Command::Kind::kSay, "Sorry, I cannot see anything there.", {}});
    state_ = State::kIdle;
    EndExchange(now_ns);
    return o;
  }
  if (state_ != State::kAsking || !asking_ || now_ns < deadline_ns()) return {};
  const bool confirming = Confirming();
  if (asking_->attempt < 2) return confirming ? AskToLook(2, now_ns) : Ask(2, now_ns);
  state_ = State::kIdle;
  asking_.reset();
  if (confirming) return {};  // nobody answered: nobody was pointing at anything
  Output o;
  o.decision = Decision{Decision::Outcome::kGaveUp};
  o.commands.push_back(
      {Command::Kind::kSay, "Sorry, I did not understand. Let us try again later.", {}});
  EndExchange(now_ns);
  return o;
}

Output Dialogue::OnDelivered(int64_t now_ns) {
  if (state_ == State::kDelivering) {
    state_ = State::kIdle;
    EndExchange(now_ns);
  }
  return {};
}

}  // namespace deixis::dialogue
