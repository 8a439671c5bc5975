// A wave as what it is: a raised hand swinging sideways, again and again (our recogniser; the
// paper's DTW against one person's template stays selectable, WaveParams::method).
//
// Why: the paper's wave features (δw = |neck − hand|, θw = the elbow angle) describe one way of
// waving, the bent-elbow wave of its template. A straight-arm wave keeps θw near π and swings δw
// little; a wave above the head or with both hands matches none of the template's frames. People
// who never trained the robot wave in all these ways (UTKinect's subjects wave both arms over the
// head, MSR Action3D has high, horizontal and two-handed waves). What every wave shares is the
// hand going left and right, several times, while raised.
//
// How, per hand and per frame, in the person's own axes (features::BodyAxes: up the sensor's
// vertical, lateral across the shoulders, forward out of the chest; their median over a second,
// features::BodyAxesMedian, as skeleton_features publishes them), so that a person facing the
// sensor at an angle waves the same: the hand about its shoulder gives x (lateral), h (up) and z
// (forward).
//  - Turning points of x with hysteresis: an extreme becomes a turning point when x comes back from
//    it by `amplitude_m`.
//  - A swing (one turning point to the next) counts when it lasts at most `max_swing_frames` and
//    goes sideways more than forward: |Δx| ≥ `forward_dominance` · the range of z over it (a throw,
//    a punch or a push goes forward; a straight arm waving over the head swings forward and back
//    too, as far as half its sideways travel in MSR Action3D's high waves, so this is a loose
//    test), and in one of two ways:
//     - an arc: the hand rises to `arc_min_height_m` above its shoulder during the swing. People
//       wave with the whole arm in big arcs, from the hip to over the head and back (UTKinect's
//       subjects with both arms, MSR Action3D's two-hand wave, one of the HuPBA test sequences
//       with one): up and down as much as sideways, and low for part of each swing.
//     - held up: the hand is on average at least `min_height_m` above its shoulder over the swing
//       (the mean of its frames: the hand turning about the elbow dips below the shoulder at the
//       outer end of each swing; the lowest frame decided before 2026-12-17 and missed those
//       waves) and goes sideways more than up and down (|Δx| ≥ `dominance` · the range of h): the
//       bent-elbow wave and the horizontal arm wave. Drawing in the air and a golf or tennis
//       swing go up and down too.
//       An arc must also go sideways at least `arc_dominance` times as far as up and down: a
//       whole-arm wave swings 1-6 times as far sideways as it rises and falls (median 1.7-3.2 in
//       MSR Action3D's high and two-hand waves and UTKinect's waves), the strokes of a drawn X,
//       a hand catch or a golf swing that pass over the shoulder 0.5-1.0 times.
//     - a sweep: the hand stays at least `sweep_min_height_m` (below the shoulder, at the chest)
//       and moves almost only sideways, |Δx| ≥ `sweep_dominance` · the range of h: the
//       horizontal arm wave across the chest (MSR Action3D's a02: 0.6-1.0 m sideways and 0.03-0.2
//       m up and down, 20-40 cm below the shoulder), and people who wave with the forearm level.
//       Off when `sweep_dominance` is 0.
//    When the other hand mirrors the swing (moves the other way sideways, at least half as far),
//    only an arc counts: two arms swinging in and out together are a two-handed wave when the
//    hands go up over the head and a clap when they stay in front of the chest or the shoulders.
//    Also, with `mirror_min_height_m` below 1 m, a mirrored swing whose hand stays that far above
//    its shoulder throughout, held up as above: two hands crossing over the head, a little above
//    it, not an arc (UTKinect s05 waves so, 12-29 cm above the shoulders, and the mirror test took
//    it for a clap and ended the wave; the claps of UTKinect and MSR Action3D never stay above
//    the shoulder over a swing). Chosen per fold after the rest (recognition_eval.cc); 1: off.
//    With `other_hand_max` above 0, a swing that is neither an arc nor such a mirrored swing
//    held up does not count when the other hand goes sideways too, either way, more than that
//    share of its travel: the body turning with both fists (side-boxing), or a clap in which one
//    hand does most of the travel. In a one-handed wave the other hand hangs still. 0: off.
//  - Each swing after the first of a run must go back along the path of the swing before it (the
//    last that counted): the mean distance of its frames from that path at most `retrace` times
//    its sideways travel (0: no such test), over its frames within that path's sideways range
//    (all of them when fewer than three are): a swing may go on beyond where the last turned. A
//    wave is an oscillation, the hand going to and fro along one arc; the strokes of a drawn X or
//    tick, a catch and the back-swing of a throw or a tennis swing go one way along one path and
//    come back along another. A swing that fails this test and passes the others starts a new run:
//    it may be the first swing of a wave.
//  - Once the wave is announced, a swing may last `continue_factor` times `max_swing_frames`:
//    people slow down as they go on waving (UTKinect's whole-arm waves: 1.5-2.3 s a half swing
//    after the first two), and the announcement is the only decision that false alarms depend on.
//  - Once the wave is announced, up to `odd_swings` swings in a row that do not count do not end
//    it (they do not count either, and the wave reported ends at the last swing that did).
//  - `min_swings` counting swings in a row are a wave, announced at once: at the end of the
//    second swing by default, the first moment a back-and-forth is certain. A swing that does not
//    count, a pause longer than `max_swing_frames` or tracking lost for longer than that ends
//    it. The wave reported runs from when the hand was raised before its first turning point to
//    when it came down after the last (each at most `max_swing_frames` away), as UTKinect labels
//    a waving.
//  - With `lowered_ends` 1, a swing whose frames all held the hand up (at least `min_height_m`)
//    also ends where the hand is first lowered below that, if it went the amplitude sideways: the
//    last raised extreme is its turning point. Otherwise a wave's last swing is known only when
//    the hand comes back sideways by the amplitude, and a hand lowered from the inner end of a
//    bent-elbow wave goes down in front of the body, on sideways in the same direction, and never
//    comes back: a wave of one back-and-forth (two swings) was then one swing short. Most
//    bent-elbow wavers raise the hand in front of the body and swing it out first
//    (`gesture-stats`' outward_first_share: 0.35 in HuPBA, 0 in the TestSequences), so this is
//    how their waves end when they wave briefly. Off in the shipped grid: on the recordings the
//    folds gained nothing by it (recognition_eval.cc says what it cost); `--grid` can try it.
//  - With `motion_bounds` 1 the wave reported is the swinging itself: from the last frame at
//    which the hand was still where its first swing set off (back over the frames before that
//    swing's turning point while the hand was raised, until it stood still: 5 frames within a
//    tenth of the amplitude) to where it came to the end of the swing after the last that counted
//    (forward the same way, no further than the hand stayed raised or one longest swing). HuPBA's
//    and the TestSequences' labels are drawn so: the waving, not the raising and lowering of the
//    arm or the holds between (HuPBA sequence 12: the hand raised at frame 51, swinging from 92
//    to 180, lowered at 200; labelled 92-182). Off, the wave runs from the raise to the lowering,
//    as UTKinect labels it. No detection or announcement changes with it.
//  - Confidence: 1 − amplitude_m / (the mean sideways travel of its swings): 0 for a wave that
//    just reaches the threshold, 0.5 for swings twice as wide, towards 1 for wide ones.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace deixis::gestures {

struct WaveSwingParams {
  float amplitude_m = 0.10f;
  int min_swings = 2;
  int max_swing_frames = 30;  // at the 30 Hz the readers and the sensor give
  float min_height_m = -0.10f;
  float dominance = 1.0f;
  float arc_min_height_m = 0.30f;
  float forward_dominance = 0.5f;
  float arc_dominance = 0.0f;  // 0: any arc counts (the recogniser before it existed)
  float sweep_min_height_m = -0.35f;
  float sweep_dominance = 0.0f;  // 0: no sweeps
  int odd_swings = 0;    // once recognised, this many odd swings in a row do not end the wave
  float retrace = 0.0f;  // 0: off; else the largest mean path distance / sideways travel
  float continue_factor = 1.0f;  // once announced, swings up to this times max_swing_frames count
  int lowered_ends = 0;          // 1: a held-up swing ends where the hand is lowered (see above)
  int motion_bounds = 0;         // 1: the wave reported is the swinging itself (see above)
  float mirror_min_height_m = 1.0f;  // a mirrored swing held this high counts (see above); 1: off
  float other_hand_max = 0.0f;       // a swing that is no arc: the other hand's share of it; 0: off
};

// A queue in a vector: pushed at the back, dropped from the front by moving a head that is
// compacted now and then; indexed from the head. Cheaper than std::deque for the few dozen
// frames a swing holds, which a training walks through for every configuration.
template <typename T>
class FrameQueue {
 public:
  size_t size() const { return v_.size() - head_; }
  bool empty() const { return v_.size() == head_; }
  const T& operator[](size_t k) const { return v_[head_ + k]; }
  const T& front() const { return v_[head_]; }
  const T& back() const { return v_.back(); }
  typename std::vector<T>::const_iterator begin() const {
    return v_.begin() + static_cast<std::ptrdiff_t>(head_);
  }
  typename std::vector<T>::const_iterator end() const { return v_.end(); }
  void push_back(const T& t) { v_.push_back(t); }
  void pop_back() { v_.pop_back(); }
  void pop_front() { drop_front(1); }
  void drop_front(size_t n) {
    head_ += n;
    if (head_ == v_.size()) {
      clear();
    } else if (head_ >= 64 && head_ * 2 >= v_.size()) {
      v_.erase(v_.begin(), v_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
  }
  void clear() {
    v_.clear();
    head_ = 0;
  }

 private:
  std::vector<T> v_;
  size_t head_ = 0;
};

class WaveSwings {
 public:
  struct Sample {
    bool valid = false;  // the arm and its shoulder tracked
    Eigen::Vector3f hand{0, 0, 0}, shoulder{0, 0, 0};
    bool other_valid = false;  // the other hand, for the mirror test
    Eigen::Vector3f other_hand{0, 0, 0};
    Eigen::Vector3f up{0, 1, 0}, lateral{1, 0, 0};  // the body's axes (the sensor's when unknown)
  };
  struct Event {
    enum class Type { kRecognized, kEnded } type;
    int64_t begin, end;
    float confidence;
  };
  explicit WaveSwings(const WaveSwingParams& p) : p_(p) {}
  void Push(int64_t index, const Sample& s, std::vector<Event>* out);
  void Flush(std::vector<Event>* out);

 private:
  struct Point {
    int64_t index;
    float x, h, z;
    float ox;  // the other hand's x (NaN when not tracked)
  };
  void EndRun(std::vector<Event>* out);
  // motion_bounds: where the run's first swing (buf_[0..extreme_]) set off, and where the hand
  // came to rest after the run's last swing.
  int64_t MotionBegin() const;
  int64_t MotionEnd() const;
  // The longest swing that counts: max_swing_frames, and continue_factor times that once the wave
  // is announced.
  int Limit() const {
    return recognized_ ? static_cast<int>(std::lround(p_.max_swing_frames * p_.continue_factor))
                       : p_.max_swing_frames;
  }
  bool SwingCounts(size_t from, size_t to, float* travel) const;
  bool LoweredAfterHeldUpSwing() const;
  void EndIfTooLong(int64_t index, std::vector<Event>* out);
  // The mean distance of buf_[from..to] (x, h) from path_, the last counted swing's, over the
  // frames within path_'s sideways range when at least three are.
  float PathDistance(size_t from, size_t to) const;
  // buf_[0..extreme_] counts: one more swing of the run, announced at the min_swings-th.
  void CountSwing(float travel, int64_t index, std::vector<Event>* out);
  WaveSwingParams p_;
  int64_t last_index_ = -1;
  int direction_ = 0;       // +1 x rising, -1 falling, 0 before the first turning point
  FrameQueue<Point> buf_;   // frames since the last turning point (it is buf_[0] once known)
  FrameQueue<Point> hist_;  // motion_bounds: the last 4 longest swings' frames
  size_t extreme_ = 0;      // index into buf_ of the running extreme
  // Before the first turning point: the candidates for the lowest and the highest x of the last
  // max_swing_frames frames, as monotonic queues of (index, x): the front is the extreme (the
  // latest of equal ones), found in constant time per frame and not by a scan of the window,
  // which was most of a training's time (the hand is at rest in most frames). Rebuilt from buf_
  // when the search starts afresh (window_ready_ false).
  struct Candidate {
    int64_t index;
    float x;
  };
  FrameQueue<Candidate> lo_q_, hi_q_;
  bool window_ready_ = false;
  // The current run of counting swings.
  int swings_ = 0;
  float travel_sum_ = 0;
  int64_t run_begin_ = 0, last_turn_ = 0;
  int64_t motion_begin_ = 0;           // motion_bounds: where the run's first swing set off
  int64_t last_good_turn_ = 0;         // the last turning point of a swing that counted
  std::vector<Eigen::Vector2f> path_;  // the hand's path (x, h) over that swing
  int odd_ = 0;                        // odd swings since it
  int64_t raised_since_ = -1;          // first frame of the current stretch with the hand raised
  int64_t raised_until_ = -1;          // last frame with the hand raised
  bool recognized_ = false;
  int64_t begin_ = 0;  // of the wave recognised
  float confidence_ = 0;
};

}  // namespace deixis::gestures
