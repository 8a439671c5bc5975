// The metrics of paper section 3.1: the Jaccard index with "do not care" frames around each
// labelled boundary, and F1 where a detection is a true positive when its overlap with a
// labelled instance reaches a threshold.
#pragma once

#include <vector>

namespace deixis::eval {

struct Span {
  int begin, end;  // frames, inclusive
};

// Overlap of two intervals: |A ∩ B| / |A ∪ B|.
double Overlap(const Span& a, const Span& b);

// Frame-level Jaccard |T ∩ D| / |T ∪ D| over a sequence of `frames` frames, leaving out `dnc`
// frames around each boundary of each labelled instance: for 7, the three frames before it, the
// boundary frame and the three after (floor((dnc−1)/2) before, floor(dnc/2) after). When neither
// the labels nor the detections cover any frame the index is undefined: NaN (left out of means).
double JaccardDnc(const std::vector<Span>& truth, const std::vector<Span>& detected, int frames,
                  int dnc);

struct Counts {
  int tp = 0, fp = 0, fn = 0;
  Counts& operator+=(const Counts& o) {
    tp += o.tp;
    fp += o.fp;
    fn += o.fn;
    return *this;
  }
  // 2TP / (2TP + FP + FN); 1 when there was nothing to find and nothing was found.
  double F1() const { return tp + fp + fn == 0 ? 1.0 : 2.0 * tp / (2.0 * tp + fp + fn); }
};

// One-to-one matching, best overlaps first: each labelled instance is matched at most once, by
// the detection overlapping it most among those reaching `min_overlap`.
Counts MatchByOverlap(const std::vector<Span>& truth, const std::vector<Span>& detected,
                      double min_overlap);

}  // namespace deixis::eval
