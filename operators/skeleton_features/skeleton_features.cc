#include "operators/skeleton_features/skeleton_features.h"

#include "graph/registry.h"
#include "operators/common/body_convert.h"

namespace deixis::ops {
namespace {

msg::ArmFeatures ToMessage(const features::ArmFeatures& a) {
  return msg::ArmFeatures(a.valid, a.neck_hand, a.elbow_angle, a.hip_hand,
                          msg::Vec3(a.hand.x(), a.hand.y(), a.hand.z()),
                          msg::Vec3(a.elbow.x(), a.elbow.y(), a.elbow.z()));
}

}  // namespace

graph::Contract SkeletonFeatures::GetContract() {
  return graph::ContractBuilder("skeleton_features",
                                "paper 2.1.1: wave, point and face features of a tracked body")
      .In(kBody)
      .Out(kFeatures)
      .Bool("normalize_wave_distance", false, "divide δw by the arm length (paper: not used)")
      .String("min_tracking", "inferred", {"inferred", "tracked"},
              "lowest joint tracking state a feature may use")
      .Int("face_every_f", 1, 1, 60, "frames", "F of eq. 1: sample one frame out of every F")
      .Double("face_threshold_deg", 10.0, 0.0, 90.0, "deg", "D of eq. 1: smallest change that counts")
      .Build();
}

SkeletonFeatures::SkeletonFeatures(const graph::Params& p)
    : face_(static_cast<int>(p.GetInt("face_every_f")),
            static_cast<float>(p.GetDouble("face_threshold_deg"))) {
  arm_opt_.normalize_wave_distance = p.GetBool("normalize_wave_distance");
  arm_opt_.min_tracking = p.GetString("min_tracking") == "tracked" ? kinect::Tracking::kTracked
                                                                   : kinect::Tracking::kInferred;
}

Status SkeletonFeatures::Process(graph::Context& ctx) {
  const msg::BodyFrame* body = ctx.Get(kBody);
  if (body == nullptr) return OkStatus();
  // A new person (or the same one re-acquired) starts a new face sequence.
  if (body->body_id() != body_id_) {
    face_.Reset();
    body_id_ = body->body_id();
  }
  const kinect::Skeleton s = kinect::SkeletonFromMessage(*body);
  const features::ArmFeatures left = features::ComputeArm(s, features::Side::kLeft, arm_opt_);
  const features::ArmFeatures right = features::ComputeArm(s, features::Side::kRight, arm_opt_);
  const features::FaceFeatureSampler::Sample f = face_.Push(kinect::FaceFromMessage(*body));

  auto& fbb = ctx.builder();
  auto hdr = ctx.MakeHeader(kFeatures, body->header() ? body->header()->stamp_ns() : ctx.NowNs());
  msg::FeatureFrameBuilder b(fbb);
  b.add_header(hdr);
  b.add_frame_index(body->frame_index());
  const msg::ArmFeatures l = ToMessage(left), r = ToMessage(right);
  b.add_left(&l);
  b.add_right(&r);
  const msg::FaceFeatures face(f.valid, f.pitch, f.roll, f.yaw);
  b.add_face(&face);
  ctx.Emit(kFeatures, b.Finish());
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(SkeletonFeatures);

}  // namespace deixis::ops
