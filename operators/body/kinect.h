// Kinect v2 body model: the 25 joints in JointType order, and a skeleton as plain data.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace deixis::kinect {

enum Joint : int {
  kSpineBase = 0,
  kSpineMid = 1,
  kNeck = 2,
  kHead = 3,
  kShoulderLeft = 4,
  kElbowLeft = 5,
  kWristLeft = 6,
  kHandLeft = 7,
  kShoulderRight = 8,
  kElbowRight = 9,
  kWristRight = 10,
  kHandRight = 11,
  kHipLeft = 12,
  kKneeLeft = 13,
  kAnkleLeft = 14,
  kFootLeft = 15,
  kHipRight = 16,
  kKneeRight = 17,
  kAnkleRight = 18,
  kFootRight = 19,
  kSpineShoulder = 20,
  kHandTipLeft = 21,
  kThumbLeft = 22,
  kHandTipRight = 23,
  kThumbRight = 24,
};
inline constexpr int kJointCount = 25;
// A joint further than this from the sensor in any axis is not a measurement (a depth sensor sees
// a few metres): readers mark it not tracked.
inline constexpr float kMaxJointM = 100.0f;
// A position a sensor can have measured: finite and within kMaxJointM in every axis.
inline bool Measurable(const Eigen::Vector3f& p) {
  return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxJointM;
}

enum class Tracking : uint8_t { kNotTracked = 0, kInferred = 1, kTracked = 2 };

// One body, camera space in metres (y up, z forward, +x to the sensor's left).
struct Skeleton {
  std::array<Eigen::Vector3f, kJointCount> joint;
  std::array<Tracking, kJointCount> tracking{};
  bool tracked = false;  // false: the sensor lost the body this frame

  // Usable: the body is tracked, the joint's state is at least `min` and its coordinates finite.
  bool Usable(int j, Tracking min = Tracking::kInferred) const {
    return tracked && static_cast<uint8_t>(tracking[j]) >= static_cast<uint8_t>(min) &&
           joint[j].allFinite();
  }
};

// Face orientation in degrees, as the Kinect SDK gives it.
struct FaceAngles {
  bool tracked = false;
  float pitch = 0, yaw = 0, roll = 0;
};

// The Kinect SDK sample's conversion of a face rotation quaternion to degrees. An all-zero
// quaternion means "no face" and yields tracked = false, never an angle of zero.
FaceAngles FaceAnglesFromQuaternion(float x, float y, float z, float w);

}  // namespace deixis::kinect
