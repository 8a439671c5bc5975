#include "operators/depth_ingest/depth_ingest.h"

#include <algorithm>
#include <cmath>

#include "graph/registry.h"

namespace deixis::ops {

graph::Contract DepthIngest::GetContract() {
  return graph::ContractBuilder("depth_ingest", "sensor side: bodies and depth images at 30 Hz")
      .Out(kBody)
      .Out(kDepth)
      .String("source", "recording", {"recording", "sim"}, "where frames come from")
      .Path("path", "", "recording file (relative: from the profile's folder)")
      .Path("scenario", "", "scenario file (source sim)")
      .Double("depth_rate_hz", 5.0, 0.1, 30.0, "Hz", "depth frames per second (source sim)")
      .Double("rate_hz", 30.0, 0.1, 1000.0, "Hz", "frame rate of the stream")
      .Bool("loop", false, "play the recording again at its end")
      .Build();
}

DepthIngest::DepthIngest(const graph::Params& p)
    : source_(p.GetString("source")), path_(p.GetString("path")), scenario_path_(p.GetString("scenario")),
      rate_hz_(p.GetDouble("rate_hz")), depth_rate_hz_(p.GetDouble("depth_rate_hz")), loop_(p.GetBool("loop")) {}

namespace {
constexpr int kW = 512, kH = 424;
const seg::Intrinsics kKinect{365.0f, 365.0f, 256.0f, 212.0f};  // Kinect v2 depth camera, nominal
}  // namespace

Status DepthIngest::Open(graph::Context& ctx) {
  if (source_ == "sim") {
    if (scenario_path_.empty()) return InvalidArgument("source `sim` needs `scenario`");
    DEIXIS_RETURN_IF_ERROR(sim::ReadScenario(scenario_path_, &scenario_));
    body_ = std::make_unique<sim::BodySim>(scenario_.person, scenario_.screenplay, scenario_.seed);
    scene_ = seg::RenderBoxes(kW, kH, kKinect, scenario_.sensor_height_m, scenario_.Boxes());
    noisy_.resize(scene_.size());
    noise_state_ ^= scenario_.seed * 0x2545F4914F6CDD1Dull;
    t0_ = ctx.NowNs();
    ctx.ScheduleAt(t0_);
    return OkStatus();
  }
  if (path_.empty()) return InvalidArgument("source `recording` needs `path`");
  DEIXIS_RETURN_IF_ERROR(ingest::ReadHr2iRecording(path_, &rec_));
  t0_ = ctx.NowNs();
  ctx.ScheduleAt(t0_);
  return OkStatus();
}

Status DepthIngest::OnTimer(graph::Context& ctx) {
  const int64_t now = ctx.NowNs();
  if (body_ != nullptr) {
    const double t = frame_index_ / rate_hz_;
    if (t > scenario_.duration_s) return EndOfStream();
    const int every = std::max(1, static_cast<int>(std::lround(rate_hz_ / depth_rate_hz_)));
    if (frame_index_ % every == 0) EmitDepth(ctx, now);
    EmitBody(ctx, body_->At(t), now);
  } else {
    if (next_ >= rec_.frames.size()) {
      if (!loop_) return EndOfStream();
      next_ = 0;
    }
    EmitBody(ctx, rec_.frames[next_++], now);
  }
  ++frame_index_;
  // Frames on a fixed grid from the first one, so a late timer does not shift the stream.
  ctx.ScheduleAt(t0_ + static_cast<int64_t>(std::llround(frame_index_ * 1e9 / rate_hz_)));
  return OkStatus();
}

// Kinect v2 depth noise: about 1.5 mm at 1 m, growing with the square of the distance; a fast
// generator (xorshift, the sum of four uniforms as a near-normal), seeded by the scenario.
void DepthIngest::EmitDepth(graph::Context& ctx, int64_t now) {
  auto next = [this] {
    noise_state_ ^= noise_state_ << 13;
    noise_state_ ^= noise_state_ >> 7;
    noise_state_ ^= noise_state_ << 17;
    return noise_state_;
  };
  for (size_t i = 0; i < scene_.size(); ++i) {
    const uint16_t d = scene_[i];
    if (d == 0) {
      noisy_[i] = 0;
      continue;
    }
    const uint64_t r = next();
    const float n = (static_cast<float>(r & 0xFFFF) + static_cast<float>((r >> 16) & 0xFFFF) +
                     static_cast<float>((r >> 32) & 0xFFFF) + static_cast<float>((r >> 48) & 0xFFFF)) / 65535.0f - 2.0f;
    const float z = d * 0.001f;
    const float sigma_mm = 1.5f * z * z;
    noisy_[i] = static_cast<uint16_t>(std::max(1.0f, std::round(d + n * 1.732f * sigma_mm)));
  }
  auto& fbb = ctx.builder();
  auto data = fbb.CreateVector(noisy_);
  const msg::Intrinsics k(kKinect.fx, kKinect.fy, kKinect.cx, kKinect.cy);
  auto hdr = ctx.MakeHeader(kDepth, now);
  ctx.Emit(kDepth, msg::CreateDepthFrame(fbb, hdr, frame_index_, kW, kH, &k, data));
}

void DepthIngest::EmitBody(graph::Context& ctx, const ingest::BodySample& s, int64_t now) {
  auto& fbb = ctx.builder();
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
}

DEIXIS_REGISTER_OPERATOR(DepthIngest);

}  // namespace deixis::ops
