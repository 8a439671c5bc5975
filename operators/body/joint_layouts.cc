#include "operators/body/joint_layouts.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace deixis::kinect {
namespace {

constexpr int kNone = -1;

// Kinect v1 SDK order (HipCenter ... FootRight) to v2 joints.
constexpr std::array<int, 20> kV1ToV2 = {
    kSpineBase, kSpineMid,      kNeck,       kHead,       kShoulderLeft, kElbowLeft, kWristLeft,
    kHandLeft,  kShoulderRight, kElbowRight, kWristRight, kHandRight,    kHipLeft,   kKneeLeft,
    kAnkleLeft, kFootLeft,      kHipRight,   kKneeRight,  kAnkleRight,   kFootRight};

// k4abt_joint_id_t (Azure Kinect Body Tracking SDK 1.x, 32 joints) to v2 joints.
constexpr std::array<int, 32> kAzureToV2 = {
    kSpineBase,  kSpineMid,  kSpineShoulder, kNeck,       kNone,      kShoulderLeft,  kElbowLeft,
    kWristLeft,  kHandLeft,  kHandTipLeft,   kThumbLeft,  kNone,      kShoulderRight, kElbowRight,
    kWristRight, kHandRight, kHandTipRight,  kThumbRight, kHipLeft,   kKneeLeft,      kAnkleLeft,
    kFootLeft,   kHipRight,  kKneeRight,     kAnkleRight, kFootRight, kHead,          kNone,
    kNone,       kNone,      kNone,          kNone};

// COCO-17 keypoint indices.
enum Coco : int {
  kCocoNose = 0,
  kCocoEarLeft = 3,
  kCocoEarRight = 4,
  kCocoShoulderLeft = 5,
  kCocoShoulderRight = 6,
  kCocoElbowLeft = 7,
  kCocoElbowRight = 8,
  kCocoWristLeft = 9,
  kCocoWristRight = 10,
  kCocoHipLeft = 11,
  kCocoHipRight = 12,
  kCocoKneeLeft = 13,
  kCocoKneeRight = 14,
  kCocoAnkleLeft = 15,
  kCocoAnkleRight = 16,
};

// MediaPipe Pose landmark indices.
enum MediaPipe : int {
  kMpNose = 0,
  kMpEarLeft = 7,
  kMpEarRight = 8,
  kMpShoulderLeft = 11,
  kMpShoulderRight = 12,
  kMpElbowLeft = 13,
  kMpElbowRight = 14,
  kMpWristLeft = 15,
  kMpWristRight = 16,
  kMpPinkyLeft = 17,
  kMpPinkyRight = 18,
  kMpIndexLeft = 19,
  kMpIndexRight = 20,
  kMpThumbLeft = 21,
  kMpThumbRight = 22,
  kMpHipLeft = 23,
  kMpHipRight = 24,
  kMpKneeLeft = 25,
  kMpKneeRight = 26,
  kMpAnkleLeft = 27,
  kMpAnkleRight = 28,
  kMpFootLeft = 31,
  kMpFootRight = 32,
};

// A tracker's joint in Kinect's frame and metres, with its state.
struct Seen {
  Eigen::Vector3f p;
  Tracking state = Tracking::kNotTracked;
};

Tracking StateOf(float confidence) {
  if (!(confidence > 0.0f)) return Tracking::kNotTracked;  // NaN included
  return confidence < 0.5f ? Tracking::kInferred : Tracking::kTracked;
}

class Builder {
 public:
  Builder(Axes axes, float unit, const TrackerJoint* joints)
      : axes_(axes), unit_(unit), joints_(joints) {}

  Seen Get(int i) const {
    Seen s;
    const TrackerJoint& j = joints_[i];
    s.p = Eigen::Vector3f(j.x, j.y, j.z) * unit_;
    if (axes_ == Axes::kOptical) s.p = Eigen::Vector3f(-s.p.x(), -s.p.y(), s.p.z());
    s.state = StateOf(j.confidence);
    if (!Measurable(s.p)) s.state = Tracking::kNotTracked;
    return s;
  }
  // The mean of tracker joints: Inferred when all were seen (it is made, not measured).
  Seen Mean(std::initializer_list<int> idx) const {
    Seen s;
    s.p.setZero();
    for (int i : idx) {
      Seen g = Get(i);
      if (g.state == Tracking::kNotTracked) return {};
      s.p += g.p;
    }
    s.p /= static_cast<float>(idx.size());
    s.state = Tracking::kInferred;
    return s;
  }
  // A joint seen as such, but marked Inferred (a wrist standing in for a hand).
  Seen AsInferred(int i) const {
    Seen s = Get(i);
    if (s.state == Tracking::kTracked) s.state = Tracking::kInferred;
    return s;
  }

 private:
  Axes axes_;
  float unit_;
  const TrackerJoint* joints_;
};

void Set(Skeleton* out, int v2, const Seen& s) {
  if (s.state == Tracking::kNotTracked) return;
  out->joint[v2] = s.p;
  out->tracking[v2] = s.state;
}

// The trunk and head of the 2D pose layouts (COCO, MediaPipe): made from shoulders, hips, ears.
void PoseTrunk(const Builder& b, int nose, int ear_l, int ear_r, int sh_l, int sh_r, int hip_l,
               int hip_r, Skeleton* out) {
  Seen head = b.Mean({ear_l, ear_r});
  if (head.state == Tracking::kNotTracked) head = b.AsInferred(nose);
  Set(out, kHead, head);
  const Seen neck = b.Mean({sh_l, sh_r});
  Set(out, kNeck, neck);
  Set(out, kSpineShoulder, neck);
  const Seen base = b.Mean({hip_l, hip_r});
  Set(out, kSpineBase, base);
  if (neck.state != Tracking::kNotTracked && base.state != Tracking::kNotTracked)
    Set(out, kSpineMid, {0.5f * (neck.p + base.p), Tracking::kInferred});
}

}  // namespace

int JointCountOf(Layout l) {
  switch (l) {
    case Layout::kKinectV1:
      return 20;
    case Layout::kKinectV2:
      return kJointCount;
    case Layout::kAzureKinect:
      return 32;
    case Layout::kCoco17:
      return 17;
    case Layout::kMediaPipe33:
      return 33;
  }
  return 0;
}

std::string_view NameOf(Layout l) {
  switch (l) {
    case Layout::kKinectV1:
      return "kinect_v1";
    case Layout::kKinectV2:
      return "kinect_v2";
    case Layout::kAzureKinect:
      return "azure_kinect";
    case Layout::kCoco17:
      return "coco17";
    case Layout::kMediaPipe33:
      return "mediapipe33";
  }
  return "unknown";
}

Status SkeletonFromLayout(Layout layout, Axes axes, float metres_per_unit,
                          const TrackerJoint* joints, int count, Skeleton* out) {
  const int want = JointCountOf(layout);
  if (want == 0)
    return InvalidArgument(fmt::format("unknown joint layout {}", static_cast<int>(layout)));
  if (axes != Axes::kKinect && axes != Axes::kOptical)
    return InvalidArgument(fmt::format("unknown axes {}", static_cast<int>(axes)));
  if (!(metres_per_unit > 0.0f) || !std::isfinite(metres_per_unit))
    return InvalidArgument(
        fmt::format("metres per unit {} is not a positive number", metres_per_unit));
  if (joints == nullptr || count != want)
    return InvalidArgument(fmt::format("layout {} has {} joints, {} given", NameOf(layout), want,
                                       joints == nullptr ? 0 : count));
  *out = Skeleton{};
  out->tracked = true;
  for (int k = 0; k < kJointCount; ++k) {
    out->joint[k].setConstant(std::numeric_limits<float>::quiet_NaN());
    out->tracking[k] = Tracking::kNotTracked;
  }
  const Builder b(axes, metres_per_unit, joints);
  switch (layout) {
    case Layout::kKinectV1:
      for (int i = 0; i < 20; ++i) Set(out, kV1ToV2[i], b.Get(i));
      out->joint[kSpineShoulder] = out->joint[kNeck];
      out->tracking[kSpineShoulder] = out->tracking[kNeck];
      break;
    case Layout::kKinectV2:
      for (int i = 0; i < kJointCount; ++i) Set(out, i, b.Get(i));
      break;
    case Layout::kAzureKinect:
      for (int i = 0; i < 32; ++i)
        if (kAzureToV2[i] != kNone) Set(out, kAzureToV2[i], b.Get(i));
      break;
    case Layout::kCoco17: {
      PoseTrunk(b, kCocoNose, kCocoEarLeft, kCocoEarRight, kCocoShoulderLeft, kCocoShoulderRight,
                kCocoHipLeft, kCocoHipRight, out);
      const std::pair<int, int> limbs[] = {
          {kShoulderLeft, kCocoShoulderLeft}, {kShoulderRight, kCocoShoulderRight},
          {kElbowLeft, kCocoElbowLeft},       {kElbowRight, kCocoElbowRight},
          {kWristLeft, kCocoWristLeft},       {kWristRight, kCocoWristRight},
          {kHipLeft, kCocoHipLeft},           {kHipRight, kCocoHipRight},
          {kKneeLeft, kCocoKneeLeft},         {kKneeRight, kCocoKneeRight},
          {kAnkleLeft, kCocoAnkleLeft},       {kAnkleRight, kCocoAnkleRight}};
      for (auto [v2, c] : limbs) Set(out, v2, b.Get(c));
      Set(out, kHandLeft, b.AsInferred(kCocoWristLeft));
      Set(out, kHandRight, b.AsInferred(kCocoWristRight));
      Set(out, kFootLeft, b.AsInferred(kCocoAnkleLeft));
      Set(out, kFootRight, b.AsInferred(kCocoAnkleRight));
      break;
    }
    case Layout::kMediaPipe33: {
      PoseTrunk(b, kMpNose, kMpEarLeft, kMpEarRight, kMpShoulderLeft, kMpShoulderRight, kMpHipLeft,
                kMpHipRight, out);
      const std::pair<int, int> limbs[] = {
          {kShoulderLeft, kMpShoulderLeft}, {kShoulderRight, kMpShoulderRight},
          {kElbowLeft, kMpElbowLeft},       {kElbowRight, kMpElbowRight},
          {kWristLeft, kMpWristLeft},       {kWristRight, kMpWristRight},
          {kHandTipLeft, kMpIndexLeft},     {kHandTipRight, kMpIndexRight},
          {kThumbLeft, kMpThumbLeft},       {kThumbRight, kMpThumbRight},
          {kHipLeft, kMpHipLeft},           {kHipRight, kMpHipRight},
          {kKneeLeft, kMpKneeLeft},         {kKneeRight, kMpKneeRight},
          {kAnkleLeft, kMpAnkleLeft},       {kAnkleRight, kMpAnkleRight},
          {kFootLeft, kMpFootLeft},         {kFootRight, kMpFootRight}};
      for (auto [v2, m] : limbs) Set(out, v2, b.Get(m));
      Set(out, kHandLeft, b.Mean({kMpIndexLeft, kMpPinkyLeft}));
      Set(out, kHandRight, b.Mean({kMpIndexRight, kMpPinkyRight}));
      break;
    }
  }
  return OkStatus();
}

}  // namespace deixis::kinect
