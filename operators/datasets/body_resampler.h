// A tracker's body stream resampled onto a fixed rate by the tracker's own time stamps.
//
// The recognisers and their models work at 30 Hz (the Kinect v2 body rate). A tracker may give
// 15 Hz, 7-15 Hz with repeats (UTKinect's Kinect v1 capture), or 30 Hz with jitter. The resampler
// lays a grid at `rate_hz` from the first frame's time and gives, for each grid time, the frame
// within a tenth of a period of it (as it is: a 30 Hz tracker passes unchanged), else the linear
// interpolation of the two frames around it: the same interpolation as the dataset readers'
// (operators/datasets/kinect_v1_readers.h), so a file fed live gives the frames it gives read.
// A grid time is given as soon as a frame at or after it has come: a 15 Hz stream is delayed by
// at most one of its frames. Across a gap longer than `max_gap_ns` nothing is interpolated: the
// grid starts again at the frame after it.
#pragma once

#include <cstdint>
#include <vector>

#include "operators/datasets/hr2i_reader.h"

namespace deixis::ingest {

class BodyResampler {
 public:
  BodyResampler(double rate_hz, int64_t max_gap_ns);

  enum class Fed {
    kOk,         // taken; `out` has the grid frames it completed (none, one or several)
    kRestarted,  // taken after a gap (or its time is far from the grid's): the grid starts anew
    kRepeated,   // the same time as the previous frame, which was already given: dropped
    kBackwards,  // a time before the previous frame's: dropped
  };
  // The tracker's frame at its time `t_ns`: appends to `out` the grid frames it completes, in
  // order.
  Fed Add(int64_t t_ns, const BodySample& s, std::vector<BodySample>* out);

  // Interpolation between two frames at `alpha` in [0, 1]: joints linear where both frames have
  // them (the lower of the two tracking states), else not tracked; the body tracked only when
  // both are; the face linear when both have one, else the nearer frame's.
  static BodySample Lerp(const BodySample& a, const BodySample& b, float alpha);

 private:
  int64_t GridTime(int64_t k) const;

  double rate_hz_;
  int64_t max_gap_ns_, snap_ns_;
  bool have_prev_ = false;
  int64_t prev_t_ = 0, t0_ = 0;
  int64_t next_k_ = 0;  // the next grid index to give
  BodySample prev_;
};

}  // namespace deixis::ingest
