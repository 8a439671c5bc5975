// Streaming subsequence DTW (paper 2.1.2, eq. 2–7) in O(m) time and memory per incoming frame.
//
// The matrix M of eq. 2 over the reference R = r_1..r_m and the unbounded stream S is kept one
// column at a time; each cell also carries the stream index where its warping path starts (the
// `w_1 = (1, k)` of eq. 6), so the begin frame of a match is known without backtracking and no
// window is ever re-aligned. Subsequence matching: m_{0,j} = 0 for every j (a path may start at
// any frame). A match is spotted when m_{m,k} ≤ μ (eq. 5).
//
// Reporting follows SPRING (Sakurai, Faloutsos, Yamamuro, ICDE 2007), so that each gesture is
// reported once: the best cell under μ is held as a candidate and reported as soon as no cell of
// the current column can still lead to a cheaper match overlapping it; then every cell whose path
// starts inside the reported match is reset. The paper instead stops at the first frame under μ
// and re-runs; this reports the same gesture at its cheapest alignment, with its begin and end.
//
// Ties between predecessors are broken in a fixed order (diagonal, then the same frame one model
// row down, then the previous frame on the same row), the same order the brute-force reference
// in the tests uses when it backtracks.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace deixis::dtw {

inline constexpr int kMaxDims = 3;
using Feature = std::array<float, kMaxDims>;

// d(r, s) of eq. 3 (Hamming) or eq. 4 (weighted L1), over the first `dims` components.
struct Distance {
  enum class Kind { kWeightedL1, kHamming };
  Kind kind = Kind::kWeightedL1;
  int dims = 2;
  Feature weights{1, 1, 1};  // α_k for kWeightedL1

  float operator()(const Feature& r, const Feature& s) const {
    float d = 0;
    if (kind == Kind::kHamming) {
      for (int k = 0; k < dims; ++k) d += r[k] != s[k] ? 1.0f : 0.0f;
    } else {
      for (int k = 0; k < dims; ++k) d += weights[k] * (r[k] > s[k] ? r[k] - s[k] : s[k] - r[k]);
    }
    return d;
  }
};

struct Match {
  int64_t begin = 0;        // stream index of the first frame of the match
  int64_t end = 0;          // stream index of the last frame
  float cost = 0;           // m_{m,end}
  int64_t reported_at = 0;  // stream index at which it could be reported
};

class StreamingDtw {
 public:
  StreamingDtw(std::vector<Feature> reference, Distance distance, float threshold);

  // Feeds frame `index` (strictly increasing; gaps in the indices are allowed and simply not
  // seen by the recurrence). Returns a match when one is reported at this frame. `onset`, when
  // given, is set when a new candidate first falls under μ at this frame (eq. 5 holds for the
  // first time): the gesture is there, though its best alignment is not final yet.
  std::optional<Match> Push(int64_t index, const Feature& s, std::optional<Match>* onset = nullptr);
  // Reports the held candidate, if any (end of stream, or a long gap in tracking).
  std::optional<Match> Flush();
  // Forgets everything: the next frame starts afresh.
  void Reset();

  size_t length() const { return ref_.size(); }
  float threshold() const { return mu_; }
  // The current column's last cell, m_{m,j} (for tests and diagnostics).
  float last_cost() const { return cost_.back(); }

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<Feature> ref_;
  Distance dist_;
  float mu_;
  std::vector<float> cost_, next_cost_;  // column j-1 and j, rows 1..m at [0..m-1]
  std::vector<int64_t> start_, next_start_;
  bool have_column_ = false;
  float cand_cost_ = kInf;
  int64_t cand_begin_ = 0, cand_end_ = 0;
};

}  // namespace deixis::dtw
