#include "operators/simulator/sim_user.h"

#include <algorithm>

namespace deixis::sim {

SimUser::SimUser(const UserParams& p, std::vector<Eigen::Vector3f> objects,
                 std::vector<Gesture> after_done, double last_scripted_end_s, uint64_t seed)
    : p_(p),
      objects_(std::move(objects)),
      after_done_(std::move(after_done)),
      last_scripted_end_s_(last_scripted_end_s),
      rng_(seed) {}

namespace {
bool EndsWith(const std::string& s, const std::string& tail) {
  return !tail.empty() && s.size() >= tail.size() &&
         s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

void SimUser::OnQuestion(uint32_t id, const Eigen::Vector3f& about, const std::string& text,
                         double) {
  question_ = Pending{id, about, text};
  for (const auto& [say, said] : says_)
    if (EndsWith(said, text)) question_->say_id = say;
}

void SimUser::OnCommand(uint32_t id, bool is_say, const std::string& text, double now_s) {
  robot_active_s_ = now_s;
  busy_.push_back(id);
  if (!is_say) return;
  says_.emplace_back(id, text);
  if (question_ && question_->say_id == 0 && EndsWith(text, question_->text))
    question_->say_id = id;
}

void SimUser::OnCommandFinished(uint32_t id, double now_s) {
  robot_active_s_ = now_s;
  busy_.erase(std::remove(busy_.begin(), busy_.end(), id), busy_.end());
  says_.erase(
      std::remove_if(says_.begin(), says_.end(), [id](const auto& s) { return s.first == id; }),
      says_.end());
  if (question_ && question_->say_id == id) {
    // The robot has asked: answer after a reaction time.
    const Pending q = *question_;
    question_.reset();
    if (p_.answers != AnswerBy::kNone && meant_ >= 0 && !objects_.empty()) {
      int nearest = 0;
      for (size_t i = 1; i < objects_.size(); ++i)
        if ((objects_[i] - q.about).squaredNorm() < (objects_[nearest] - q.about).squaredNorm())
          nearest = static_cast<int>(i);
      Reaction r;
      r.yes = nearest == meant_;
      r.answer_to = q.id;
      r.at_s = now_s + std::max(0.2, std::normal_distribution<double>(p_.reaction_s,
                                                                      p_.reaction_sd_s)(rng_));
      if (p_.answers == AnswerBy::kGesture) {
        r.kind = Reaction::Kind::kGesture;
        r.gesture.action = r.yes ? Action::kNod : Action::kShake;
        r.gesture.start_s = r.at_s;
      } else {
        r.kind = Reaction::Kind::kVoice;
      }
      due_.push_back(r);
    }
  }
  if (decided_ && busy_.empty() && !done_) Done(now_s);
}

void SimUser::OnDecision(double now_s) {
  decided_ = true;
  if (busy_.empty()) Done(now_s);
}

void SimUser::Done(double now_s) {
  done_ = true;
  done_at_ = now_s;
  for (const Gesture& g : after_done_) {
    Reaction r;
    r.kind = Reaction::Kind::kGesture;
    r.gesture = g;
    r.gesture.start_s = now_s + g.start_s;
    r.at_s = r.gesture.start_s;
    due_.push_back(r);
  }
}

std::vector<Reaction> SimUser::Due(double now_s) {
  if (!done_) {
    const bool still = busy_.empty() && !question_ && due_.empty() &&
                       now_s > last_scripted_end_s_ &&
                       now_s - std::max(robot_active_s_, own_end_s_) > p_.idle_s;
    if (still || now_s > last_scripted_end_s_ + p_.done_timeout_s) Done(now_s);
  }
  std::vector<Reaction> out;
  std::stable_sort(due_.begin(), due_.end(),
                   [](const Reaction& a, const Reaction& b) { return a.at_s < b.at_s; });
  while (!due_.empty() && due_.front().at_s <= now_s) {
    out.push_back(due_.front());
    due_.erase(due_.begin());
  }
  return out;
}

std::optional<double> SimUser::QuietAfter() const {
  if (!done_ || !due_.empty() || question_) return std::nullopt;
  return done_at_;
}

}  // namespace deixis::sim
