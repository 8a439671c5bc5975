// The static pointing detector (paper 2.1.3, eq. 8) as plain logic: the pointing_estimator operator
// and the offline evaluation drive it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "operators/gestures/frame_input.h"
#include "operators/gestures/gesture_params.h"

namespace deixis::gestures {

// Eq. 8: pointing is recognised when for F_p consecutive frames δp > T_d, θp > T_ea and the hand
// moves less than `max_hand_step_m` from one frame to the next. Up to two frames of lost tracking
// inside a hold are tolerated (the Kinect drops joints for a frame now and then); a longer loss or
// a frame that breaks the conditions ends the hold.
class PointDetector {
 public:
  struct Event {
    enum class Type { kRecognized, kEnded } type;
    Side arm;
    int64_t begin, end;  // kRecognized: the F_p frames so far; kEnded: the whole hold
  };
  explicit PointDetector(const PointParams& p) : p_(p) {}
  void Push(const FrameInput& f, std::vector<Event>* out);
  void Flush(int64_t last_index, std::vector<Event>* out);

 private:
  struct Hold {
    int count = 0;
    int64_t begin = 0, last = -1;
    Eigen::Vector3f hand{0, 0, 0};
    bool recognized = false;
  };
  void Step(Hold& h, Side side, const ArmInput& a, int64_t index, std::vector<Event>* out);
  PointParams p_;
  Hold left_, right_;
};

}  // namespace deixis::gestures
