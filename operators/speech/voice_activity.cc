#include "operators/speech/voice_activity.h"

#include <algorithm>
#include <cmath>

namespace deixis::speech {

VoiceActivity::VoiceActivity(const VadOptions& o) : o_(o) {
  frame_ = std::max(1, o.rate / 50);
  preroll_max_ = static_cast<size_t>(o.preroll_ms * o.rate / 1000);
  const size_t window = static_cast<size_t>(std::max(1.0, o.floor_window_ms / 20.0));
  history_.assign(window, o.initial_floor_db);
  floor_db_ = o.initial_floor_db;
}

void VoiceActivity::Feed(const int16_t* s, size_t n, std::vector<Utterance>* out) {
  for (size_t i = 0; i < n; ++i) {
    partial_.push_back(s[i]);
    if (static_cast<int>(partial_.size()) == frame_) {
      Frame(partial_.data(), out);
      partial_.clear();
    }
  }
}

void VoiceActivity::Frame(const int16_t* f, std::vector<Utterance>* out) {
  double e = 0;
  for (int i = 0; i < frame_; ++i) e += double(f[i]) * f[i];
  const double db = 10.0 * std::log10(e / frame_ + 1.0);
  // The floor: the quietest frame of the window (minimum statistics).
  history_.pop_front();
  history_.push_back(db);
  floor_db_ = *std::min_element(history_.begin(), history_.end());
  const bool voiced = db > floor_db_ + o_.start_db;
  const double frame_ms = 1000.0 * frame_ / o_.rate;
  if (!active_) {
    voiced_run_ = voiced ? voiced_run_ + 1 : 0;
    if (voiced_run_ >= o_.start_frames) {
      active_ = true;
      silent_frames_ = 0;
      current_ = {};
      current_.samples.assign(preroll_.begin(), preroll_.end());
      current_.first_sample = position_ - static_cast<int64_t>(preroll_.size());
      voiced_samples_ = 0;
    }
  }
  if (active_) {
    current_.samples.insert(current_.samples.end(), f, f + frame_);
    if (voiced) {
      silent_frames_ = 0;
      voiced_samples_ += frame_;
      current_.voice_end = position_ + frame_;
    } else {
      ++silent_frames_;
    }
    const double length_ms = 1000.0 * current_.samples.size() / o_.rate;
    if (silent_frames_ * frame_ms >= o_.hangover_ms || length_ms >= o_.max_ms) {
      if (1000.0 * voiced_samples_ / o_.rate >= o_.min_ms) out->push_back(std::move(current_));
      current_ = {};
      active_ = false;
      voiced_run_ = 0;
      preroll_.clear();
    }
  } else {
    for (int i = 0; i < frame_; ++i) preroll_.push_back(f[i]);
    while (preroll_.size() > preroll_max_) preroll_.pop_front();
  }
  position_ += frame_;
}

}  // namespace deixis::speech
