// BodyFrame message <-> kinect::Skeleton (the only place the two meet).
#pragma once

#include "messages/messages.h"
#include "operators/body/kinect.h"

namespace deixis::kinect {

// Joints missing from the message (fewer than 25) are NotTracked.
inline Skeleton SkeletonFromMessage(const msg::BodyFrame& m) {
  Skeleton s;
  s.tracked = m.tracked();
  const auto* joints = m.joints();
  for (int j = 0; j < kJointCount; ++j) {
    if (joints == nullptr || j >= static_cast<int>(joints->size())) {
      s.joint[j].setConstant(std::numeric_limits<float>::quiet_NaN());
      s.tracking[j] = Tracking::kNotTracked;
      continue;
    }
    const msg::Joint* jt = joints->Get(j);
    s.joint[j] = {jt->x(), jt->y(), jt->z()};
    s.tracking[j] = static_cast<Tracking>(std::min<uint8_t>(static_cast<uint8_t>(jt->state()), 2));
  }
  return s;
}

inline FaceAngles FaceFromMessage(const msg::BodyFrame& m) {
  FaceAngles f;
  if (!m.face_tracked() || m.face() == nullptr) return f;
  f.tracked = true;
  f.pitch = m.face()->pitch_deg();
  f.yaw = m.face()->yaw_deg();
  f.roll = m.face()->roll_deg();
  return f;
}

}  // namespace deixis::kinect
