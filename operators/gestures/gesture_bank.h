// The dynamic gesture recognisers as plain logic: the DTW bank (wave with either arm, nod, negate;
// paper 2.1.2) with the swing recognisers beside it. No runtime types: the dtw_bank operator and
// the offline evaluation both drive it. The static pointing detector is point_detector.h.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "operators/body/kinect.h"
#include "operators/gestures/frame_input.h"
#include "operators/gestures/gesture_params.h"
#include "operators/gestures/streaming_dtw.h"
#include "operators/gestures/wave_swings.h"

namespace deixis::gestures {

struct Detection {
  Kind kind;
  Side arm;
  int64_t begin, end;   // frame indices, inclusive
  float cost;           // DTW cost (0 for the swing recognisers and pointing)
  int64_t reported_at;  // frame index at which it was known
  // True when it begins within `merge_gap_frames` of the previous match of the same recogniser:
  // the same gesture going on (a wave is several oscillations, each matching the model). The
  // first match is the gesture; continuations only extend its end.
  bool continuation = false;
  // How sure the recogniser is, in [0, 1] (0: just past its threshold): for DTW 1 − cost/μ, for
  // the swing recognisers their own margin (wave_swings.h, head_swings.h). The dialogue may ask
  // before acting on a low one.
  float confidence = 1.0f;
};

// The DTW bank, with the swing recognisers beside it. A wave of either hand (or both: a two-handed
// wave is one gesture) that begins within merge_gap_frames of the last one is its continuation.
// Output order is fixed (wave left, wave right, nod, negate) whatever the timing.
// The paper runs one thread per gesture; here the four O(m) updates take about a microsecond per
// frame together (bench/recognition_bench), far less than handing work to threads would cost, so
// they run one after the other on the operator's thread.
class DtwBank {
 public:
  // `kinds`: bit k enables Kind k (the offline grid search runs one gesture at a time).
  explicit DtwBank(const GestureParams& p, unsigned kinds = 0x7);
  // The same frame index again is ignored; one before the last is a new stream (the sensor side
  // restarted and counts from 0 again): what is held is flushed and every recogniser starts afresh,
  // as for a new DtwBank. Without it the recognisers took the new frames for the old stream's past,
  // and a wave recogniser's buffer grew until the new indices caught up with the old ones.
  void Push(const FrameInput& f, std::vector<Detection>* out);
  void Flush(std::vector<Detection>* out);  // end of stream: report what is held

 private:
  struct Recogniser {
    Kind kind;
    Side arm;
    dtw::StreamingDtw dtw;
    int64_t max_gap;  // frames; the face is sampled every F frames, so its gap allows F more
    int64_t last = -1;
  };
  void Feed(Recogniser& r, int64_t index, const dtw::Feature& s, std::vector<Detection>* out);
  void Report(Recogniser& r, const dtw::Match& m, int64_t at, std::vector<Detection>* out);
  // Appends `d`, marking it a continuation when it begins within merge_gap_frames of the last
  // detection of the same gesture and arm, whichever recogniser made that one.
  void Emit(Detection d, std::vector<Detection>* out);
  int64_t last_end_[4][3];
  void ForgetLastEnds();  // no detection before: the next is no continuation
  void Swings(HeadSwings& h, Kind kind, const std::vector<HeadSwings::Event>& ev,
              std::vector<Detection>* out);
  std::vector<Recogniser> rec_;
  void HandSwing(WaveSwings& w, Side side, const FrameInput& f, std::vector<Detection>* out);
  void WaveEvents(Side side, std::vector<Detection>* out);
  bool swings_ = false, wave_swings_ = false, wave_dtw_ = true;
  HeadSwings nod_swings_, nod_face_swings_, negate_swings_;
  bool nod_head_ = true, nod_face_ = false;  // the nod's signals (HeadParams::signal)
  WaveSwings left_swings_, right_swings_;
  std::vector<HeadSwings::Event> scratch_;
  std::vector<WaveSwings::Event> wave_scratch_;
  unsigned kinds_;
  int64_t merge_gap_;
  int64_t nod_swings_max_;
  int64_t wave_merge_gap_;
  int64_t last_face_ = -1;
  int64_t last_index_ = -1;  // of the last frame pushed (a new stream's begin below it)
};

}  // namespace deixis::gestures
