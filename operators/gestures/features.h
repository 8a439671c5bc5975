// Gesture-specific features of paper section 2.1.1, as plain logic (no runtime types).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "operators/body/kinect.h"

namespace deixis::features {

enum class Side { kLeft, kRight };

struct ArmFeatureOptions {
  // δw divided by the arm length (|shoulder−elbow| + |elbow−hand|), so that it lies in [0, ~1.2]
  // for every body size. The paper suggests it ("could be normalized") but did not use it.
  bool normalize_wave_distance = false;
  kinect::Tracking min_tracking = kinect::Tracking::kInferred;
};

struct ArmFeatures {
  bool valid = false;     // false: a needed joint was not tracked or not finite
  float neck_hand = 0;    // δw = |neck − hand|
  float elbow_angle = 0;  // θw = θp = angle(elbow→shoulder, elbow→hand), radians in [0, π]
  float hip_hand = 0;     // δp = |hand − hip| on the same side
  Eigen::Vector3f hand{0, 0, 0};  // ρp
  Eigen::Vector3f elbow{0, 0, 0};
  Eigen::Vector3f shoulder{0, 0, 0};
};

// The person's own axes, for features that must not depend on which way the person faces: `up`
// the sensor's vertical (its frame is y-up; see the .cc for why not the spine), `lateral` from the
// left shoulder to the right one, made horizontal. The third axis, forward (out of the chest), is
// up × lateral. Invalid when a shoulder is missing or the shoulders are less than 5 cm apart
// horizontally.
struct BodyAxes {
  bool valid = false;
  Eigen::Vector3f up{0, 1, 0}, lateral{1, 0, 0};
};
BodyAxes ComputeBodyAxes(const kinect::Skeleton& s,
                         kinect::Tracking min_tracking = kinect::Tracking::kInferred);

// The body's axes over the last `frames` frames: the median of their lateral axes, component by
// component, made perpendicular to up again (our departure; the paper has no body axes). A Kinect
// v1-era tracker turns the whole torso with an arm swept across it: in MSR Action3D's horizontal
// arm waves (a02_s02_e01) the shoulder and hip lines yaw from -13 degrees at rest to between -24
// and -57 in step with the hand, 0.4 s a swing, so that in each frame's own axes the
// outstretched hand seemed to go forward and back by 0.7 m while it went 0.85 m sideways (the
// sensor saw 0.2 m forward), and the wave recogniser took it for a punch. A person turns to face
// someone in a second or more: the median of a second keeps a person who stands at an angle at
// that angle and ignores a swing's twist. Frames without axes are skipped; `frames` of them in a
// row empty the window. frames <= 1: each frame's own axes.
inline constexpr int kBodyAxesMedianFrames = 30;
class BodyAxesMedian {
 public:
  explicit BodyAxesMedian(int frames = kBodyAxesMedianFrames) : frames_(frames) {}
  BodyAxes Push(const BodyAxes& a);
  void Reset();

 private:
  int frames_;
  int missing_ = 0;
  std::vector<Eigen::Vector3f> ring_;
  size_t next_ = 0;
  std::vector<float> sorted_[3];  // each component of ring_, sorted
};

// The angle at `b` between b→a and b→c, radians; NaN when a leg has zero length.
float JointAngle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c);

ArmFeatures ComputeArm(const kinect::Skeleton& s, Side side, const ArmFeatureOptions& opt);

// Eq. 1: one frame out of every F is sampled; ΔO is the change of each angle since the previous
// sample, and f = (|ΔO| ≥ D)·sign(ΔO). A frame without a face breaks the chain: the next sample
// after it has no previous one and yields no feature (it is not a zero change).
class FaceFeatureSampler {
 public:
  struct Sample {
    bool valid = false;  // false on non-sampled frames, missing faces and after a gap
    int8_t pitch = 0, roll = 0, yaw = 0;
  };
  FaceFeatureSampler(int every_f_frames, float threshold_deg)
      : every_(every_f_frames < 1 ? 1 : every_f_frames), threshold_(threshold_deg) {}

  // Feed every frame, in order.
  Sample Push(const kinect::FaceAngles& face);
  void Reset() {
    count_ = 0;
    have_prev_ = false;
  }

 private:
  int8_t Quantize(float delta) const;
  int every_;
  float threshold_;
  int64_t count_ = 0;
  bool have_prev_ = false;
  kinect::FaceAngles prev_;
};

}  // namespace deixis::features
