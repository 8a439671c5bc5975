// BodyFrame message <-> kinect::Skeleton and FaceAngles (the only place they meet).
#pragma once

#include <array>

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

// A BodyFrame of a skeleton and its face, into `fbb` (the sensor's writer, and tests'); the
// joints in Kinect v2 order with their tracking states.
inline flatbuffers::Offset<msg::BodyFrame> BodyFrameToMessage(
    flatbuffers::FlatBufferBuilder& fbb, flatbuffers::Offset<msg::Header> header,
    uint32_t frame_index, uint64_t body_id, const Skeleton& s, const FaceAngles& face,
    int64_t sensor_time_ns = -1) {
  std::array<msg::Joint, kJointCount> joints;
  for (int j = 0; j < kJointCount; ++j)
    joints[j] = msg::Joint(s.joint[j].x(), s.joint[j].y(), s.joint[j].z(),
                           static_cast<msg::TrackingState>(s.tracking[j]));
  auto jv = fbb.CreateVectorOfStructs(joints.data(), joints.size());
  const msg::FaceOrientation f(face.pitch, face.yaw, face.roll);
  msg::BodyFrameBuilder b(fbb);
  b.add_header(header);
  b.add_frame_index(frame_index);
  b.add_body_id(body_id);
  b.add_tracked(s.tracked);
  b.add_joints(jv);
  b.add_face_tracked(face.tracked);
  b.add_face(&f);
  b.add_sensor_time_ns(sensor_time_ns);
  return b.Finish();
}

}  // namespace deixis::kinect
