#include "operators/gestures/wave_swings.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::gestures {

int64_t WaveSwings::MotionBegin() const {
  const Point& t = buf_[0];
  const float still_m = 0.1f * p_.amplitude_m;
  // Back over the frames before the turning point, while the hand was raised, within the longest
  // swing, until it stood still (5 frames within a tenth of the amplitude, as in MotionEnd): the
  // furthest from the turning point sideways, if the hand came from far enough.
  const Point* far = nullptr;
  int still = 0;
  for (size_t k = hist_.size(); k-- > 0 && still < 5;) {
    const Point& q = hist_[k];
    if (q.index >= t.index) continue;
    if (q.index < t.index - p_.max_swing_frames || q.h < p_.min_height_m) break;
    const float from = far ? far->x : t.x;
    if (!far || std::fabs(q.x - t.x) > std::fabs(from - t.x) + still_m) {
      far = &q;
      still = 0;
    } else if (std::fabs(q.x - from) <= still_m) {
      ++still;
    }
  }
  if (far && std::fabs(far->x - t.x) >= 0.5f * p_.amplitude_m) {
    // The hand came from there: it set off at the last frame it was still near it.
    const float tol = 0.1f * std::fabs(far->x - t.x);
    int64_t begin = far->index;
    for (const Point& q : hist_)
      if (q.index > far->index && q.index < t.index && std::fabs(q.x - far->x) <= tol)
        begin = q.index;
    return begin;
  }
  // The hand was at rest at the turning point: the swing set off at the last of its frames near it
  // (the last, not the end of the first stretch near it: the hand at rest jitters).
  const float tol = 0.1f * std::fabs(buf_[extreme_].x - t.x);
  size_t k = 0;
  for (size_t j = 1; j <= extreme_; ++j)
    if (std::fabs(buf_[j].x - t.x) <= tol) k = j;
  return buf_[k].index;
}

int64_t WaveSwings::MotionEnd() const {
  // The swing in progress after the last that counted: how far it went back towards rest, while
  // the hand stayed raised, within the longest swing, until the hand stood still (5 frames within
  // a tenth of the amplitude: a hand that pauses before it is lowered).
  if (direction_ == 0 || buf_.empty() || buf_[0].index != last_good_turn_) return last_good_turn_;
  const float x0 = buf_[0].x, still_m = 0.1f * p_.amplitude_m;
  size_t far = 0;
  int still = 0;
  for (size_t k = 1; k < buf_.size() && still < 5; ++k) {
    if (buf_[k].h < p_.min_height_m || buf_[k].index - last_good_turn_ > Limit()) break;
    if (direction_ * (buf_[k].x - buf_[far].x) > still_m) {
      far = k;
      still = 0;
    } else if (std::fabs(buf_[k].x - buf_[far].x) <= still_m) {
      ++still;
    }
  }
  const float dist = std::fabs(buf_[far].x - x0);
  if (dist < 0.5f * p_.amplitude_m) return last_good_turn_;
  // The first of its frames near the furthest: where the hand got there.
  size_t k = 1;
  while (k < far && std::fabs(buf_[k].x - buf_[far].x) > 0.1f * dist) ++k;
  return buf_[k].index;
}

void WaveSwings::EndRun(std::vector<Event>* out) {
  if (recognized_) {
    int64_t end = last_good_turn_;
    if (p_.motion_bounds) {
      end = MotionEnd();
    } else if (raised_until_ > end) {
      end = std::min(raised_until_, last_good_turn_ + p_.max_swing_frames);
    }
    out->push_back({Event::Type::kEnded, begin_, end, confidence_});
  }
  recognized_ = false;
  swings_ = 0;
  path_.clear();
  odd_ = 0;
  travel_sum_ = 0;
}

void WaveSwings::Flush(std::vector<Event>* out) {
  EndRun(out);
  buf_.clear();
  hist_.clear();
  direction_ = 0;
  window_ready_ = false;
  last_index_ = -1;
  raised_since_ = raised_until_ = -1;
}

bool WaveSwings::SwingCounts(size_t from, size_t to, float* travel) const {
  const Point &a = buf_[from], &b = buf_[to];
  *travel = std::fabs(b.x - a.x);
  if (b.index - a.index > Limit()) return false;
  float hmin = a.h, hmax = a.h, zmin = a.z, zmax = a.z, hsum = 0;
  for (size_t k = from; k <= to; ++k) {
    hsum += buf_[k].h;
    hmin = std::min(hmin, buf_[k].h);
    hmax = std::max(hmax, buf_[k].h);
    zmin = std::min(zmin, buf_[k].z);
    zmax = std::max(zmax, buf_[k].z);
  }
  const float dx = b.x - a.x, dox = b.ox - a.ox;  // NaN when the other hand was not tracked
  const bool mirrored =
      std::isfinite(dox) && dx * dox < 0 && std::fabs(dox) >= 0.5f * std::fabs(dx);
  // Tried 2026-12-20 (session 21) and not kept: for a mirrored swing, the change in the two
  // hands' separation (both travels) against the forward range. Arms crossing over the head come
  // forward to pass in front of the face (UTKinect s07: each hand 0.74 m sideways, 0.80 m forward
  // and back). Held out, UTKinect 0.72 -> 0.81 and false alarms 0.11 -> 0.04 a minute, but MSR
  // Action3D 0.95 -> 0.90, and the folds moved as a whole to other wave parameters and bounds
  // (HuPBA's Jaccard 0.84 -> 0.69); results.md.
  if (*travel < p_.forward_dominance * (zmax - zmin)) return false;
  const float rise = hmax - hmin;
  if (hmax >= p_.arc_min_height_m)
    return *travel >= p_.arc_dominance * rise;                  // an arc, not a stroke
  if (mirrored && hmin < p_.mirror_min_height_m) return false;  // a clap
  // The other hand moving sideways with it, either way, more than other_hand_max times as far
  // (and not as a mirrored swing held up, above): the body turning (MSR Action3D's side-boxing:
  // both fists 0.4-0.5 m the same way), or the hands meeting in a clap with one hand doing most
  // of the travel (UTKinect s09, 0.35-0.5 of it); in a one-handed wave the other hand hangs still
  // (95 % of the swings that are no arcs: under 0.12 of the waving hand's travel).
  if (!mirrored && p_.other_hand_max > 0 && std::isfinite(dox) &&
      std::fabs(dox) > p_.other_hand_max * *travel)
    return false;
  // Held up on average, not at every frame: a bent-elbow wave's hand turns about the elbow and
  // dips below the shoulder at the outer end of each swing (HuPBA's test sequences, MSR Action3D's
  // horizontal waves at shoulder height), and the lowest frame alone ended those waves.
  const float hmean = hsum / static_cast<float>(to - from + 1);
  if (hmean >= p_.min_height_m && *travel >= p_.dominance * rise) return true;  // held up
  return p_.sweep_dominance > 0 && hmin >= p_.sweep_min_height_m &&
         *travel >= p_.sweep_dominance * rise;  // a sweep
}

// buf_[0..extreme_] is a swing that counts: one more in the current run (the first of a new one
// when none runs), announced as a wave at the min_swings-th.
void WaveSwings::CountSwing(float travel, int64_t index, std::vector<Event>* out) {
  if (swings_ == 0) {
    run_begin_ = buf_[0].index;
    if (p_.motion_bounds) motion_begin_ = MotionBegin();
    travel_sum_ = 0;
  }
  ++swings_;
  travel_sum_ += travel;
  last_turn_ = last_good_turn_ = buf_[extreme_].index;
  odd_ = 0;
  path_.clear();
  for (size_t k = 0; k <= extreme_; ++k) path_.emplace_back(buf_[k].x, buf_[k].h);
  confidence_ =
      std::clamp(1.0f - p_.amplitude_m * static_cast<float>(swings_) / travel_sum_, 0.0f, 1.0f);
  if (!recognized_ && swings_ >= p_.min_swings) {
    recognized_ = true;
    begin_ = p_.motion_bounds ? motion_begin_ : run_begin_;
    if (!p_.motion_bounds && raised_since_ >= 0 && raised_since_ < begin_)
      begin_ = std::max(raised_since_, run_begin_ - p_.max_swing_frames);
    out->push_back({Event::Type::kRecognized, begin_, index, confidence_});
  }
}

// Over the frames within the sideways range of the last swing's path, when at least three are:
// a swing that goes on beyond where the last one turned still went back along it (since
// 2026-12-22; before, every frame counted). A wave's first swing often sets off from where the
// raised hand arrived, near the middle, and the second goes on to the far side: over its whole
// length the second swing's outer part lay up to 0.3 m from the first's path, and a brief
// simulated bent-elbow wave (the arm raised to the middle, in, out, in) started a new run there.
// Held out (21 folds): wave UTKinect 0.74 -> 0.76, MSR Action3D 0.94
// -> 0.96, false waves 3 -> 1 (MSR: the folds' choices move), HuPBA's Jaccard 0.84 -> 0.82; the
// shipped parameters are the same. Strokes that go out along one path and back along another
// (a drawn X, a catch) are as far apart where their ranges overlap.
float WaveSwings::PathDistance(size_t from, size_t to) const {
  if (path_.empty()) return 0;
  float lo = path_[0].x(), hi = lo;
  for (const Eigen::Vector2f& q : path_) lo = std::min(lo, q.x()), hi = std::max(hi, q.x());
  size_t inside = 0;
  for (size_t k = from; k <= to; ++k) inside += buf_[k].x >= lo && buf_[k].x <= hi;
  const bool overlap_only = inside >= 3;
  double sum = 0;
  size_t n = 0;
  for (size_t k = from; k <= to; ++k) {
    if (overlap_only && (buf_[k].x < lo || buf_[k].x > hi)) continue;
    ++n;
    const Eigen::Vector2f p(buf_[k].x, buf_[k].h);
    float best = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector2f& q : path_) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return static_cast<float>(sum / static_cast<double>(n));
}

void WaveSwings::Push(int64_t index, const Sample& s, std::vector<Event>* out) {
  if (!s.valid || !s.hand.allFinite() || !s.shoulder.allFinite() || !s.up.allFinite() ||
      !s.lateral.allFinite())
    return;
  // Tracking lost for longer than the longest swing: what came before does not go on after it.
  // Shorter, it is a pause in the waving, and the swing over it is judged by its frames as any
  // other (until 2026-12-20 half a swing ended it: a Kinect loses a body for 0.2-1 s now and then,
  // and a waver it lost for 0.9 s in the middle of the waving got no answer in the simulated
  // user test; the recordings' figures are the same either way).
  if (last_index_ >= 0 && index - last_index_ > p_.max_swing_frames) Flush(out);
  last_index_ = index;

  const Eigen::Vector3f forward = s.up.cross(s.lateral);
  const Eigen::Vector3f d = s.hand - s.shoulder;
  const Point pt{index, d.dot(s.lateral), d.dot(s.up), d.dot(forward),
                 s.other_valid && s.other_hand.allFinite()
                     ? (s.other_hand - s.shoulder).dot(s.lateral)
                     : std::numeric_limits<float>::quiet_NaN()};
  // Finite joints far out of range can still give inf - inf: such a frame is no sample.
  if (!std::isfinite(pt.x) || !std::isfinite(pt.h) || !std::isfinite(pt.z)) return;
  if (pt.h >= p_.min_height_m) {
    if (raised_since_ < 0) raised_since_ = index;
    raised_until_ = index;
  } else {
    raised_since_ = -1;
  }
  buf_.push_back(pt);
  if (p_.motion_bounds) {
    hist_.push_back(pt);
    const int64_t keep =
        4 * static_cast<int64_t>(std::lround(p_.max_swing_frames * p_.continue_factor));
    size_t n = 0;
    while (n < hist_.size() && hist_[n].index < index - keep) ++n;
    hist_.drop_front(n);
  }

  // A run is over when the swing in progress can no longer count (its extreme is already further
  // than max_swing_frames from the last turning point), or nothing has turned for twice that (the
  // hand held still). Not at max_swing_frames itself: a turning point is only known some frames
  // after it, when the hand has come back by the amplitude.
  if (swings_ > 0 && (index - last_turn_ > 2 * Limit() ||
                      (direction_ != 0 && buf_[extreme_].index - last_turn_ > Limit())))
    EndRun(out);

  if (direction_ == 0) {
    // Before the first turning point: the lowest and highest x of the last max_swing_frames frames;
    // the first move of the amplitude away from one of them makes it the first turning point.
    const int64_t oldest = index - p_.max_swing_frames;
    while (!buf_.empty() && buf_.front().index < oldest) buf_.pop_front();
    auto add = [this](const Point& q) {
      while (!lo_q_.empty() && lo_q_.back().x >= q.x) lo_q_.pop_back();
      lo_q_.push_back({q.index, q.x});
      while (!hi_q_.empty() && hi_q_.back().x <= q.x) hi_q_.pop_back();
      hi_q_.push_back({q.index, q.x});
    };
    if (!window_ready_) {
      lo_q_.clear();
      hi_q_.clear();
      for (const Point& q : buf_) add(q);
      window_ready_ = true;
    } else {
      add(pt);
      while (lo_q_.front().index < oldest) lo_q_.pop_front();
      while (hi_q_.front().index < oldest) hi_q_.pop_front();
    }
    int64_t first;
    if (pt.x - lo_q_.front().x >= p_.amplitude_m) {
      first = lo_q_.front().index;
      direction_ = 1;
    } else if (hi_q_.front().x - pt.x >= p_.amplitude_m) {
      first = hi_q_.front().index;
      direction_ = -1;
    } else {
      return;
    }
    window_ready_ = false;
    while (buf_.front().index < first) buf_.pop_front();
    extreme_ = buf_.size() - 1;
    last_turn_ = last_good_turn_ = run_begin_ = buf_[0].index;
    return;
  }

  // buf_[0] is the last turning point.
  const bool extends = direction_ > 0 ? pt.x >= buf_[extreme_].x : pt.x <= buf_[extreme_].x;
  // The swing ends at its extreme when the hand comes back from it by the amplitude, or (with
  // lowered_ends) comes down from a held-up swing.
  if (!(p_.lowered_ends && LoweredAfterHeldUpSwing())) {
    if (extends) extreme_ = buf_.size() - 1;
    if (extends || std::fabs(pt.x - buf_[extreme_].x) < p_.amplitude_m)
      return EndIfTooLong(index, out);
  }
  {
    // Came back by the amplitude: the extreme was a turning point, ending one swing.
    float travel = 0;
    bool counts = SwingCounts(0, extreme_, &travel);
    // A swing that does not go back along the last one's path starts a new run of its own.
    const bool restart =
        counts && swings_ > 0 && p_.retrace > 0 && PathDistance(0, extreme_) > p_.retrace * travel;
    if (restart) counts = false;
    if (counts) {
      CountSwing(travel, index, out);
    } else if (recognized_ && odd_ < p_.odd_swings) {
      // A wave already announced goes on through an odd swing (too far forward, too low, too
      // slow): people's swings are not all alike. One ended the first wave of hr2i_extras'
      // TestSequence1 at frame 136 of the 180 labelled.
      ++odd_;
      last_turn_ = buf_[extreme_].index;
    } else {
      EndRun(out);
      if (restart) CountSwing(travel, index, out);
    }
    buf_.drop_front(extreme_);
    extreme_ = buf_.size() - 1;
    direction_ = -direction_;
  }
  EndIfTooLong(index, out);
}

// A swing still going after twice the longest: start looking for a first turning point afresh
// (bounds the buffer).
void WaveSwings::EndIfTooLong(int64_t index, std::vector<Event>* out) {
  if (index - buf_[0].index > 2 * Limit()) {
    EndRun(out);
    direction_ = 0;
  }
}

// The newest frame is the first with the hand lowered (below min_height_m) after a swing since the
// last turning point in which every frame held it up, and whose extreme is the amplitude sideways
// from that turning point.
bool WaveSwings::LoweredAfterHeldUpSwing() const {
  const size_t n = buf_.size();
  if (n < 3 || buf_[n - 1].h >= p_.min_height_m || buf_[n - 2].h < p_.min_height_m ||
      extreme_ == 0 || extreme_ == n - 1 ||
      std::fabs(buf_[extreme_].x - buf_[0].x) < p_.amplitude_m)
    return false;
  for (size_t k = 0; k + 1 < n; ++k)
    if (buf_[k].h < p_.min_height_m) return false;
  return true;
}

}  // namespace deixis::gestures
