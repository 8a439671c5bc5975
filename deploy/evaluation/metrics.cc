#include "deploy/evaluation/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

namespace deixis::eval {

double Overlap(const Span& a, const Span& b) {
  const int inter = std::min(a.end, b.end) - std::max(a.begin, b.begin) + 1;
  if (inter <= 0) return 0.0;
  const int uni = (a.end - a.begin + 1) + (b.end - b.begin + 1) - inter;
  return static_cast<double>(inter) / uni;
}

double JaccardDnc(const std::vector<Span>& truth, const std::vector<Span>& detected, int frames,
                  int dnc) {
  std::vector<uint8_t> t(frames, 0), d(frames, 0), skip(frames, 0);
  auto fill = [frames](std::vector<uint8_t>& v, const Span& s) {
    for (int i = std::max(0, s.begin); i <= std::min(frames - 1, s.end); ++i) v[i] = 1;
  };
  for (const Span& s : truth) fill(t, s);
  for (const Span& s : detected) fill(d, s);
  if (dnc > 0) {
    const int before = (dnc - 1) / 2, after = dnc / 2;
    for (const Span& s : truth)
      for (int b : {s.begin, s.end}) fill(skip, {b - before, b + after});
  }
  int inter = 0, uni = 0;
  for (int i = 0; i < frames; ++i) {
    if (skip[i]) continue;
    inter += t[i] && d[i];
    uni += t[i] || d[i];
  }
  return uni == 0 ? std::nan("") : static_cast<double>(inter) / uni;
}

Counts MatchByOverlap(const std::vector<Span>& truth, const std::vector<Span>& detected,
                      double min_overlap) {
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i = 0; i < static_cast<int>(truth.size()); ++i)
    for (int j = 0; j < static_cast<int>(detected.size()); ++j) {
      const double o = Overlap(truth[i], detected[j]);
      if (o >= min_overlap && o > 0) pairs.push_back({-o, i, j});
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> t_used(truth.size()), d_used(detected.size());
  Counts c;
  for (const auto& [neg, i, j] : pairs) {
    if (t_used[i] || d_used[j]) continue;
    t_used[i] = d_used[j] = true;
    ++c.tp;
  }
  c.fn = static_cast<int>(truth.size()) - c.tp;
  c.fp = static_cast<int>(detected.size()) - c.tp;
  return c;
}

}  // namespace deixis::eval
