// What the gesture recognisers read per frame: each arm's features (paper 2.1.1, 2.1.3), the face
// angles sampled for eq. 1, the head joint about the neck and the body's axes. skeleton_features
// computes it from a BodyFrame; the recognisers (gesture_bank.h, point_detector.h) and the
// offline evaluation consume it.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "operators/body/kinect.h"

namespace deixis::gestures {

// Same numbering as msg::GestureKind and the datasets' GestureType.
enum class Kind { kWave = 0, kNod = 1, kNegate = 2, kPointAt = 3 };
enum class Side { kNone = 0, kLeft = 1, kRight = 2 };

struct ArmInput {
  bool valid = false;
  float neck_hand = 0, elbow_angle = 0, hip_hand = 0;
  Eigen::Vector3f hand{0, 0, 0}, elbow{0, 0, 0}, shoulder{0, 0, 0};
};

struct FrameInput {
  int64_t index = 0;  // frame index in the stream, strictly increasing
  ArmInput left, right;
  bool face_valid = false;  // a sampled frame of eq. 1 with a face
  int8_t pitch = 0, roll = 0, yaw = 0;
  kinect::FaceAngles face;  // the raw angles, every frame (method "swings")
  // The head joint about the neck, from the skeleton (degrees): forward pitch and sideways tilt.
  bool head_valid = false;
  float head_pitch = 0, head_tilt = 0;
  // The person's axes (features::BodyAxes): up along the spine, lateral left to right shoulder.
  bool body_valid = false;
  Eigen::Vector3f up{0, 1, 0}, lateral{1, 0, 0};
};

// The head joint's pitch and tilt about the neck (degrees), for FrameInput.
void HeadAngles(const kinect::Skeleton& s, bool* valid, float* pitch, float* tilt);

}  // namespace deixis::gestures
