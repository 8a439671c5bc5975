// An alternative to the paper's facial features for nod and head shake (its section 3.1 says they
// "could be highly improved"): a model-free detector of head oscillation.
//
// Why: the paper's eq. 1 reduces the face angles to the signs of changes over F frames, then
// matches one person's template with a Hamming distance. Nods and shakes vary a lot between people
// in amplitude, speed and number of swings (PROVENANCE: pitch std 14.7° in nods, but many are
// subtle), so a template with a fixed number of ±1 samples fits few of them. What all nods share is
// that the pitch swings back and forth (and the yaw for a shake), more than the other axis does.
//
// How: per axis, a turning-point detector with hysteresis: a turning point is recorded when the
// angle comes back by at least `amplitude_deg` from its extreme since the previous turning point.
// A nod is at least `min_swings` consecutive swings of pitch (turning point to turning point), each
// within `max_swing_frames`, and during each of which the yaw's range stays below that swing's size
// divided by `dominance` (and the converse for a shake). The test is per swing, not over the whole
// run: a shake moves the face tracker's pitch by 15-20 degrees too, and a run of nods next to a
// shake must not absorb it. Frames without the signal are skipped; a loss longer
// than `max_swing_frames` ends any gesture in progress.
//
// The signals (gesture_bank.cc): for a shake, the face yaw against the face pitch. For a nod, the
// pitch of the head joint about the neck, from the skeleton, against its sideways tilt: the face
// tracker loses the face at the bottom of most nods (HuPBA: 29% of nod frames have no face, nearly
// all at the lowest point), while the skeleton's head joint is tracked throughout and moves 2–3 cm
// forward and back with each nod (about ±6°).
#pragma once

#include <cstdint>
#include <vector>

#include "operators/body/kinect.h"

namespace deixis::gestures {

struct SwingParams {
  float amplitude_deg = 6.0f;
  int min_swings = 2;
  int max_swing_frames = 20;
  float dominance = 1.5f;
  // 3: each angle is the median of itself and the samples before and after it (one frame later);
  // 1: as given. The face tracker's angles jump for single frames (HuPBA user 4's yaw flips from
  // -39 to +40 and back between three frames at the side of a shake, its pitch by 30-70°), which
  // end shakes and make false ones.
  int median = 1;
};

class HeadSwings {
 public:
  struct Event {
    enum class Type { kRecognized, kEnded } type;
    int64_t begin, end;
    // 1 − amplitude_deg / (the range of the turning points so far): 0 just past the threshold.
    float confidence = 0;
  };
  explicit HeadSwings(const SwingParams& p) : p_(p) {}
  // `value`: the angle that swings (degrees); `other`: the one that must stay calmer.
  void Push(int64_t index, bool valid, float value, float other, std::vector<Event>* out);
  void Flush(std::vector<Event>* out);

 private:
  struct Turn {
    int64_t index;
    float value;
  };
  void EndGesture(std::vector<Event>* out);
  void Reset(std::vector<Event>* out);
  void Process(int64_t index, float v, float other, std::vector<Event>* out);
  float Confidence() const;
  struct Sample {
    int64_t index;
    float v, other;
  };
  std::vector<Sample> pending_;  // median 3: the last two samples, the newer not yet processed
  SwingParams p_;
  int64_t last_index_ = -1;
  bool have_extreme_ = false;
  int direction_ = 0;         // +1 rising, -1 falling, 0 not yet known
  Turn extreme_{0, 0};        // running extreme since the last turning point
  Turn lo_{0, 0}, hi_{0, 0};  // before the first swing: the recent lowest and highest
  int64_t lo_set_off_ = 0, hi_set_off_ = 0;  // the last frame near each (Process)
  std::vector<Turn> turns_;                  // turning points of the current run of swings
  float other_min_ = 0, other_max_ = 0;      // the other axis since the last turning point
  bool recognized_ = false;
};

}  // namespace deixis::gestures
