#include "operators/depth_ingest/depth_ingest.h"

#include <cmath>

#include "graph/registry.h"

namespace deixis::ops {

graph::Contract DepthIngest::GetContract() {
  return graph::ContractBuilder("depth_ingest", "sensor side: bodies and depth images at 30 Hz")
      .Out(kBody)
      .Out(kDepth)
      .String("source", "recording", {"recording"}, "where frames come from")
      .Path("path", "", "recording file (relative: from the profile's folder)")
      .Double("rate_hz", 30.0, 0.1, 1000.0, "Hz", "frame rate of the stream")
      .Bool("loop", false, "play the recording again at its end")
      .Build();
}

DepthIngest::DepthIngest(const graph::Params& p)
    : path_(p.GetString("path")), rate_hz_(p.GetDouble("rate_hz")), loop_(p.GetBool("loop")) {}

Status DepthIngest::Open(graph::Context& ctx) {
  if (path_.empty()) return InvalidArgument("source `recording` needs `path`");
  DEIXIS_RETURN_IF_ERROR(ingest::ReadHr2iRecording(path_, &rec_));
  t0_ = ctx.NowNs();
  ctx.ScheduleAt(t0_);
  return OkStatus();
}

Status DepthIngest::OnTimer(graph::Context& ctx) {
  if (next_ >= rec_.frames.size()) {
    if (!loop_) return EndOfStream();
    next_ = 0;
  }
  const ingest::BodySample& s = rec_.frames[next_++];
  auto& fbb = ctx.builder();
  const int64_t now = ctx.NowNs();
  auto hdr = ctx.MakeHeader(kBody, now);
  std::array<msg::Joint, kinect::kJointCount> joints;
  for (int j = 0; j < kinect::kJointCount; ++j)
    joints[j] = msg::Joint(s.skeleton.joint[j].x(), s.skeleton.joint[j].y(), s.skeleton.joint[j].z(),
                           static_cast<msg::TrackingState>(s.skeleton.tracking[j]));
  auto jv = fbb.CreateVectorOfStructs(joints.data(), joints.size());
  const msg::FaceOrientation face(s.face.pitch, s.face.yaw, s.face.roll);
  msg::BodyFrameBuilder b(fbb);
  b.add_header(hdr);
  b.add_frame_index(frame_index_);
  b.add_body_id(s.body_id);
  b.add_tracked(s.skeleton.tracked);
  b.add_joints(jv);
  b.add_face_tracked(s.face.tracked);
  b.add_face(&face);
  ctx.Emit(kBody, b.Finish());
  ++frame_index_;
  // Frames on a fixed grid from the first one, so a late timer does not shift the stream.
  ctx.ScheduleAt(t0_ + static_cast<int64_t>(std::llround(frame_index_ * 1e9 / rate_hz_)));
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(DepthIngest);

}  // namespace deixis::ops
