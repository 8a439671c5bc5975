#include "operators/cluster_segmenter/depth_average.h"

#include <algorithm>
#include <cmath>

namespace deixis::seg {

void DepthAverage::Clear() {
  width_ = height_ = 0;
  mean_.clear(), count_.clear(), depth_.clear();
}

void DepthAverage::Add(const uint16_t* depth, int width, int height) {
  if (width <= 0 || height <= 0) return;
  const size_t n = static_cast<size_t>(width) * height;
  if (width != width_ || height != height_) {
    width_ = width, height_ = height;
    mean_.assign(n, 0.0f), count_.assign(n, 0), depth_.assign(n, 0);
  }
  const int cap = std::min(max_frames_, 255);
  // 3 sqrt(1 + 1/c) per count, and the noise in mm per mm² of depth.
  float spread[256];
  for (int c = 1; c < 256; ++c) spread[c] = 3.0f * std::sqrt(1.0f + 1.0f / static_cast<float>(c));
  const float noise_per_mm2 = noise_m_ * 1e-3f;  // sigma_mm = noise_m * 1000 * (d / 1000)²
  for (size_t i = 0; i < n; ++i) {
    const uint16_t d = depth[i];
    if (d == 0) continue;
    const float v = d;
    uint8_t& c = count_[i];
    float& m = mean_[i];
    if (c > 0) {
      // Three deviations of the difference between a new frame and a mean of c frames, plus the
      // millimetre the values are rounded to.
      const float gate = spread[c] * noise_per_mm2 * m * m + 1.0f;
      if (std::fabs(v - m) <= gate) {
        if (c < cap) ++c;
        m += (v - m) /
             c;  // the mean of the last frames; past the cap, a moving average of that span
      } else {
        c = 1, m = v;  // it moved: start again
      }
    } else {
      c = 1, m = v;
    }
    depth_[i] = static_cast<uint16_t>(std::lround(m));
  }
}

}  // namespace deixis::seg
