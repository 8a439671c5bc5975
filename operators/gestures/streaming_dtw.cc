#include "operators/gestures/streaming_dtw.h"

namespace deixis::dtw {

StreamingDtw::StreamingDtw(std::vector<Feature> reference, Distance distance, float threshold)
    : ref_(std::move(reference)), dist_(distance), mu_(threshold) {
  const size_t m = ref_.size();
  cost_.assign(m, kInf);
  next_cost_.assign(m, kInf);
  start_.assign(m, 0);
  next_start_.assign(m, 0);
}

void StreamingDtw::Reset() {
  std::fill(cost_.begin(), cost_.end(), kInf);
  have_column_ = false;
  cand_cost_ = kInf;
}

std::optional<Match> StreamingDtw::Flush() {
  if (cand_cost_ > mu_) return std::nullopt;
  Match out{cand_begin_, cand_end_, cand_cost_, cand_end_};
  cand_cost_ = kInf;
  for (size_t i = 0; i < cost_.size(); ++i)
    if (start_[i] <= out.end) cost_[i] = kInf;
  return out;
}

std::optional<Match> StreamingDtw::Push(int64_t t, const Feature& s, std::optional<Match>* onset) {
  const size_t m = ref_.size();
  if (m == 0) return std::nullopt;
  // Row 0 is zero at every frame, with the path starting at this frame.
  float below_cost = 0.0f;  // m_{i-1, j}   (row 0: 0)
  int64_t below_start = t;
  float diag_cost = 0.0f;  // m_{i-1, j-1} (row 0: 0, a path starting at this frame)
  int64_t diag_start = t;
  for (size_t i = 0; i < m; ++i) {
    const float left_cost = have_column_ ? cost_[i] : kInf;  // m_{i, j-1}
    const int64_t left_start = start_[i];
    float best = diag_cost;
    int64_t best_start = diag_start;
    if (below_cost < best) {
      best = below_cost;
      best_start = below_start;
    }
    if (left_cost < best) {
      best = left_cost;
      best_start = left_start;
    }
    next_cost_[i] = dist_(ref_[i], s) + best;
    next_start_[i] = best_start;
    diag_cost = left_cost;
    diag_start = left_start;
    below_cost = next_cost_[i];
    below_start = next_start_[i];
  }
  cost_.swap(next_cost_);
  start_.swap(next_start_);
  have_column_ = true;

  std::optional<Match> out;
  if (cand_cost_ <= mu_) {
    bool final_ = true;
    for (size_t i = 0; i < m && final_; ++i)
      final_ = cost_[i] >= cand_cost_ || start_[i] > cand_end_;
    if (final_) {
      out = Match{cand_begin_, cand_end_, cand_cost_, t};
      cand_cost_ = kInf;
      for (size_t i = 0; i < m; ++i)
        if (start_[i] <= out->end) cost_[i] = kInf;
    }
  }
  if (cost_[m - 1] <= mu_ && cost_[m - 1] < cand_cost_) {
    if (onset != nullptr && !(cand_cost_ <= mu_)) *onset = Match{start_[m - 1], t, cost_[m - 1], t};
    cand_cost_ = cost_[m - 1];
    cand_begin_ = start_[m - 1];
    cand_end_ = t;
  }
  return out;
}

}  // namespace deixis::dtw
