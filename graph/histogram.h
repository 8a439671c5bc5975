// A bounded-memory latency histogram: log-linear buckets (64 per octave, ~1.6% resolution), exact
// count, min and max. Percentiles come from bucket midpoints. Not thread-safe.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace deixis::graph {

class Histogram {
 public:
  void Add(int64_t v) {
    uint64_t u = v < 0 ? 0 : static_cast<uint64_t>(v);
    ++buckets_[Bucket(u)];
    ++count_;
    if (u > max_) max_ = u;
    if (u < min_) min_ = u;
    sum_ += static_cast<double>(u);
  }
  uint64_t count() const { return count_; }
  int64_t max() const { return count_ ? static_cast<int64_t>(max_) : 0; }
  int64_t min() const { return count_ ? static_cast<int64_t>(min_) : 0; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  // The q-quantile (0 < q <= 1), clamped to [min, max].
  int64_t Quantile(double q) const {
    if (count_ == 0) return 0;
    uint64_t rank = static_cast<uint64_t>(q * static_cast<double>(count_));
    if (rank == 0) rank = 1;
    if (rank > count_) rank = count_;
    uint64_t seen = 0;
    for (std::size_t b = 0; b < buckets_.size(); ++b) {
      seen += buckets_[b];
      if (seen >= rank) {
        uint64_t mid = Lower(b) + (Upper(b) - Lower(b)) / 2;
        if (mid > max_) mid = max_;
        if (mid < min_) mid = min_;
        return static_cast<int64_t>(mid);
      }
    }
    return static_cast<int64_t>(max_);
  }

 private:
  static constexpr int kSub = 64;
  static std::size_t Bucket(uint64_t v) {
    if (v < kSub) return v;
    int e = 63 - std::countl_zero(v);  // >= 6
    uint64_t sub = (v >> (e - 6)) & (kSub - 1);
    return kSub + static_cast<std::size_t>(e - 6) * kSub + sub;
  }
  static uint64_t Lower(std::size_t b) {
    if (b < kSub) return b;
    std::size_t e = (b - kSub) / kSub + 6, sub = (b - kSub) % kSub;
    return (kSub + sub) << (e - 6);
  }
  static uint64_t Upper(std::size_t b) {
    if (b < kSub) return b;
    std::size_t e = (b - kSub) / kSub + 6;
    return Lower(b) + (uint64_t{1} << (e - 6)) - 1;
  }
  std::array<uint64_t, kSub + 58 * kSub> buckets_{};
  uint64_t count_ = 0;
  uint64_t max_ = 0;
  uint64_t min_ = std::numeric_limits<uint64_t>::max();
  double sum_ = 0;
};

}  // namespace deixis::graph
