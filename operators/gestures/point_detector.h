// The static pointing detector (paper 2.1.3, eq. 8) as plain logic: the pointing_estimator operator
// and the offline evaluation drive it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <vector>

#include "operators/gestures/frame_input.h"
#include "operators/gestures/gesture_params.h"

namespace deixis::gestures {

// Eq. 8: pointing is recognised when for F_p consecutive frames δp > T_d, θp > T_ea and the hand
// is still. Up to two frames of lost tracking inside a hold are tolerated (the Kinect drops joints
// for a frame now and then); a longer loss or a frame that breaks the conditions ends the hold.
// What "still" is and what else may stand in for δp > T_d are PointParams' (gesture_params.h):
// with its defaults the hand moves less than `max_hand_step_m` from one frame to the next; with
// `hold_radius_m` it stays near the mean of the hold's last F_p frames, with `min_elevation_deg`
// an arm raised from the side is far enough from the body, and with `gap_frames` a recognised
// hold outlasts a few frames that break it, with `one_arm` both arms held out are no point, and
// with `from_rest_frames` and `other_rest_m` a hold counts only as a point made on purpose (the
// pointing hand came up from rest, the other hand rests), and with `still_m` only once the body
// has stood still.
class PointDetector {
 public:
  struct Event {
    enum class Type { kRecognized, kEnded } type;
    Side arm;
    int64_t begin, end;  // kRecognized: the F_p frames so far; kEnded: the whole hold
  };
  explicit PointDetector(const PointParams& p);
  // The same frame index again is ignored; one before the last is a new stream (the sensor side
  // restarted): the holds and the body's history are flushed first, as at the end of a stream.
  void Push(const FrameInput& f, std::vector<Event>* out);
  void Flush(int64_t last_index, std::vector<Event>* out);

 private:
  struct Sample {
    int64_t index;
    Eigen::Vector3f hand;
  };
  struct Hold {
    int count = 0;
    int64_t begin = 0, last = -1;  // first and last frame that kept the hold
    Eigen::Vector3f hand{0, 0, 0};
    bool recognized = false;
    std::vector<Sample> window;  // hold_radius_m: the hold's last F_p frames (capacity reserved)
    int64_t last_rest = -1;      // the last frame this side's hand was at rest (rest_m)
  };
  // other_ok: what other_rest_m asks of the other arm holds this frame.
  void Step(Hold& h, Side side, const ArmInput& a, bool pose, bool other_pose, bool other_ok,
            int64_t index, std::vector<Event>* out);
  // still_m: the body stood still over the last still_frames frames (torso_). Evaluated only for
  // a hold about to be recognised.
  bool BodyStill() const;
  static Eigen::Vector3f Mean(const std::vector<Sample>& w);
  static float Spread(const std::vector<Sample>& w);  // the largest distance from the mean
  bool Pose(const ArmInput& a, const Eigen::Vector3f& up) const;
  void Reset(Hold& h) const;
  PointParams p_;
  float sin_rise_, cos_elevation_;  // of max_rise_deg and min_elevation_deg
  Hold left_, right_;
  struct Torso {
    int64_t index;
    Eigen::Vector3f at;  // the shoulders' midpoint, its height (the sensor's y) set to 0
  };
  std::deque<Torso> torso_;  // still_m: the last still_frames frames with both shoulders
  int64_t last_index_ = -1;  // of the last frame pushed
};

}  // namespace deixis::gestures
