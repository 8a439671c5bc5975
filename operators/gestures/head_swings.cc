#include "operators/gestures/head_swings.h"

#include <algorithm>
#include <cmath>

namespace deixis::gestures {

float HeadSwings::Confidence() const {
  if (turns_.empty()) return 0;
  float lo = turns_.front().value, hi = lo;
  for (const Turn& t : turns_) {
    lo = std::min(lo, t.value);
    hi = std::max(hi, t.value);
  }
  return hi > lo ? std::clamp(1.0f - p_.amplitude_deg / (hi - lo), 0.0f, 1.0f) : 0.0f;
}

void HeadSwings::EndGesture(std::vector<Event>* out) {
  if (recognized_)
    out->push_back({Event::Type::kEnded, turns_.front().index, turns_.back().index, Confidence()});
  recognized_ = false;
  turns_.clear();
}

void HeadSwings::Reset(std::vector<Event>* out) {
  EndGesture(out);
  have_extreme_ = false;
  direction_ = 0;
}

void HeadSwings::Flush(std::vector<Event>* out) {
  if (!pending_.empty())
    Process(pending_.back().index, pending_.back().v, pending_.back().other, out);
  pending_.clear();
  Reset(out);
}

namespace {
float Median3(float a, float b, float c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}
}  // namespace

void HeadSwings::Push(int64_t index, bool valid, float v, float other, std::vector<Event>* out) {
  if (!valid || !std::isfinite(v) || !std::isfinite(other)) return;
  if (p_.median != 3) return Process(index, v, other, out);
  // The newest sample waits for the next one; across a loss longer than a swing it is taken as it
  // is (its neighbour is another gesture's).
  if (!pending_.empty() && index - pending_.back().index > p_.max_swing_frames) {
    Process(pending_.back().index, pending_.back().v, pending_.back().other, out);
    pending_.clear();
  }
  if (!pending_.empty()) {
    const Sample& mid = pending_.back();
    const Sample& before = pending_.size() == 2 ? pending_.front() : mid;
    const size_t from = out->size();
    Process(mid.index, Median3(before.v, mid.v, v), Median3(before.other, mid.other, other), out);
    // Known now, a frame after the sample that completed it: that is when it is announced.
    for (size_t k = from; k < out->size(); ++k)
      if ((*out)[k].type == Event::Type::kRecognized) (*out)[k].end = index;
  }
  if (pending_.size() == 2) pending_.erase(pending_.begin());
  pending_.push_back({index, v, other});
}

void HeadSwings::Process(int64_t index, float v, float other, std::vector<Event>* out) {
  if (last_index_ >= 0 && index - last_index_ > p_.max_swing_frames) Reset(out);
  last_index_ = index;
  if (!have_extreme_) {
    lo_ = hi_ = extreme_ = {index, v};
    lo_set_off_ = hi_set_off_ = index;
    have_extreme_ = true;
    direction_ = 0;
    return;
  }
  // A run of swings is over when the swing in progress can no longer count (its extreme is already
  // further than max_swing_frames from the last turning point) or nothing has turned for twice
  // that (the head held still). Not when the current frame is max_swing_frames past the last turn:
  // a turning point is only known once the head has come back by the amplitude, some frames after
  // it, and a shake of 20-frame half-swings was ended in the middle by that (HuPBA user 2 with the
  // 30-frame limit the folds without them chose).
  if (!turns_.empty() && direction_ != 0 &&
      (extreme_.index - turns_.back().index > p_.max_swing_frames ||
       index - turns_.back().index > 2 * p_.max_swing_frames)) {
    EndGesture(out);
  }
  if (direction_ == 0) {
    // Waiting for the first move of the amplitude away from the lowest or highest recent angle.
    // Stale extremes follow slow drift. The first turning point is where the head set off from
    // that extreme: the last frame still within a quarter of the amplitude of it, with the
    // extreme's angle. Not the extreme's own frame, a noise peak anywhere in the stillness before:
    // HuPBA user 3's face yaw, still at -4 +- 2 degrees, peaked at -1.2 thirty frames before the
    // shake set off; the shake was reported from there, and its first swing, timed from there,
    // could be longer than max_swing_frames and lost.
    const float near = 0.25f * p_.amplitude_deg;
    if (index - lo_.index > p_.max_swing_frames || v <= lo_.value)
      lo_ = {index, v}, lo_set_off_ = index;
    else if (v <= lo_.value + near)
      lo_set_off_ = index;
    if (index - hi_.index > p_.max_swing_frames || v >= hi_.value)
      hi_ = {index, v}, hi_set_off_ = index;
    else if (v >= hi_.value - near)
      hi_set_off_ = index;
    if (v - lo_.value >= p_.amplitude_deg || hi_.value - v >= p_.amplitude_deg) {
      const bool rising = v - lo_.value >= p_.amplitude_deg;
      direction_ = rising ? 1 : -1;
      turns_ = {rising ? Turn{lo_set_off_, lo_.value} : Turn{hi_set_off_, hi_.value}};
      other_min_ = other_max_ = other;
      extreme_ = {index, v};
    }
    return;
  }
  other_min_ = std::min(other_min_, other);
  other_max_ = std::max(other_max_, other);
  const bool extends = direction_ > 0 ? v >= extreme_.value : v <= extreme_.value;
  if (extends) {
    extreme_ = {index, v};
    return;
  }
  if (std::fabs(v - extreme_.value) < p_.amplitude_deg) return;
  // Came back by the amplitude: the extreme was a turning point. The swing that ends there belongs
  // to the gesture when the other axis moved less than its size divided by `dominance` during it;
  // otherwise (a head shake also moves the face tracker's pitch, a glance aside moves both) the run
  // so far is over and a new one may start at this turning point.
  const float swing = turns_.empty() ? 0.0f : std::fabs(extreme_.value - turns_.back().value);
  if (turns_.empty() || extreme_.index - turns_.back().index > p_.max_swing_frames ||
      other_max_ - other_min_ > swing / p_.dominance) {
    EndGesture(out);
    turns_ = {extreme_};
  } else {
    turns_.push_back(extreme_);
  }
  other_min_ = other_max_ = other;
  direction_ = -direction_;
  extreme_ = {index, v};
  const int swings = static_cast<int>(turns_.size()) - 1;
  if (!recognized_ && swings >= p_.min_swings) {
    recognized_ = true;
    out->push_back({Event::Type::kRecognized, turns_.front().index, index, Confidence()});
  }
}

}  // namespace deixis::gestures
