#include "operators/datasets/body_resampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deixis::ingest {

BodyResampler::BodyResampler(double rate_hz, int64_t max_gap_ns)
    : rate_hz_(rate_hz),
      max_gap_ns_(max_gap_ns),
      snap_ns_(static_cast<int64_t>(std::llround(0.1e9 / rate_hz))) {}

int64_t BodyResampler::GridTime(int64_t k) const {
  return t0_ + static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / rate_hz_));
}

BodySample BodyResampler::Lerp(const BodySample& a, const BodySample& b, float alpha) {
  BodySample o = a;
  o.skeleton.tracked = a.skeleton.tracked && b.skeleton.tracked;
  for (int j = 0; j < kinect::kJointCount; ++j) {
    const auto sa = a.skeleton.tracking[j], sb = b.skeleton.tracking[j];
    if (sa == kinect::Tracking::kNotTracked || sb == kinect::Tracking::kNotTracked) {
      o.skeleton.joint[j].setConstant(std::numeric_limits<float>::quiet_NaN());
      o.skeleton.tracking[j] = kinect::Tracking::kNotTracked;
      continue;
    }
    // Written as the dataset readers write it (a + t (b - a)), for the same floats.
    o.skeleton.joint[j] = a.skeleton.joint[j] + alpha * (b.skeleton.joint[j] - a.skeleton.joint[j]);
    o.skeleton.tracking[j] = std::min(sa, sb);
  }
  if (a.face.tracked && b.face.tracked) {
    o.face.pitch = a.face.pitch + alpha * (b.face.pitch - a.face.pitch);
    o.face.yaw = a.face.yaw + alpha * (b.face.yaw - a.face.yaw);
    o.face.roll = a.face.roll + alpha * (b.face.roll - a.face.roll);
  } else {
    o.face = alpha < 0.5f ? a.face : b.face;
  }
  return o;
}

BodyResampler::Fed BodyResampler::Add(int64_t t, const BodySample& s,
                                      std::vector<BodySample>* out) {
  Fed fed = Fed::kOk;
  if (have_prev_) {
    if (t < prev_t_) return Fed::kBackwards;
    if (t == prev_t_) {
      // A repeated time stamp: it replaces the previous frame unless that one was given already.
      if (next_k_ > 0 && std::llabs(GridTime(next_k_ - 1) - prev_t_) <= snap_ns_)
        return Fed::kRepeated;
      prev_ = s;
      return Fed::kOk;
    }
    if (t - prev_t_ > max_gap_ns_) {
      have_prev_ = false;
      fed = Fed::kRestarted;
    }
  }
  if (!have_prev_) {
    t0_ = t;
    next_k_ = 0;
    have_prev_ = true;
  }
  for (int64_t tk = GridTime(next_k_); tk <= t + snap_ns_; tk = GridTime(++next_k_)) {
    if (std::llabs(tk - t) <= snap_ns_) {
      out->push_back(s);
    } else if (next_k_ > 0 && tk > prev_t_) {
      const double alpha = static_cast<double>(tk - prev_t_) / static_cast<double>(t - prev_t_);
      out->push_back(Lerp(prev_, s, static_cast<float>(alpha)));
    } else {
      out->push_back(prev_);  // within a tenth of a period after the previous frame
    }
  }
  prev_t_ = t;
  prev_ = s;
  return fed;
}

}  // namespace deixis::ingest
