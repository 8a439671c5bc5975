#include "operators/skeleton_features/skeleton_features.h"

#include "graph/options.h"
#include "graph/registry.h"
#include "operators/body/body_convert.h"
#include "operators/gestures/frame_input.h"
#include "operators/gestures/gesture_params.h"

namespace deixis::ops {
namespace {

msg::ArmFeatures ToMessage(const features::ArmFeatures& a) {
  return msg::ArmFeatures(a.valid, a.neck_hand, a.elbow_angle, a.hip_hand,
                          msg::Vec3(a.hand.x(), a.hand.y(), a.hand.z()),
                          msg::Vec3(a.elbow.x(), a.elbow.y(), a.elbow.z()),
                          msg::Vec3(a.shoulder.x(), a.shoulder.y(), a.shoulder.z()));
}

}  // namespace

namespace {
using Options = SkeletonFeatures::Options;
const graph::OptionsSpec<Options>& Spec() {
  static const auto* s =
      &(new graph::OptionsSpec<Options>())
           ->Path("gestures", &Options::gestures,
                  "trained gesture parameters (deixis train): F, D of eq. 1, δw normalisation")
           .String("min_tracking", &Options::min_tracking, {"inferred", "tracked"},
                   "lowest joint tracking state a feature may use");
  return *s;
}
}  // namespace

graph::Contract SkeletonFeatures::GetContract() {
  return graph::ContractBuilder("skeleton_features",
                                "paper 2.1.1: wave, point and face features of a tracked body")
      .In(kBody)
      .Out(kFeatures)
      .Options(Spec())
      .Build();
}

SkeletonFeatures::SkeletonFeatures(const graph::Params& p) : SkeletonFeatures(Spec().From(p)) {}

SkeletonFeatures::SkeletonFeatures(const Options& o) : gestures_path_(o.gestures) {
  arm_opt_.min_tracking =
      o.min_tracking == "tracked" ? kinect::Tracking::kTracked : kinect::Tracking::kInferred;
}

Status SkeletonFeatures::Open(graph::Context&) {
  if (gestures_path_.empty())
    return InvalidArgument("needs `gestures:`, the parameters written by deixis train");
  gestures::GestureParams g;
  DEIXIS_RETURN_IF_ERROR(gestures::ReadGestureParams(gestures_path_, &g));
  face_ = features::FaceFeatureSampler(g.face.every_f, g.face.threshold_deg);
  arm_opt_.normalize_wave_distance = g.wave.normalize;
  return OkStatus();
}

Status SkeletonFeatures::Process(graph::Context& ctx) {
  const msg::BodyFrame* body = ctx.Get(kBody);
  if (body == nullptr) return OkStatus();
  // A new person (or the same one re-acquired) starts a new face sequence.
  if (body->body_id() != body_id_) {
    face_.Reset();
    axes_.Reset();
    body_id_ = body->body_id();
  }
  const kinect::Skeleton s = kinect::SkeletonFromMessage(*body);
  const features::ArmFeatures left = features::ComputeArm(s, features::Side::kLeft, arm_opt_);
  const features::ArmFeatures right = features::ComputeArm(s, features::Side::kRight, arm_opt_);
  const kinect::FaceAngles angles = kinect::FaceFromMessage(*body);
  const features::FaceFeatureSampler::Sample f = face_.Push(angles);
  bool head_valid = false;
  float head_pitch = 0, head_tilt = 0;
  gestures::HeadAngles(s, &head_valid, &head_pitch, &head_tilt);

  auto& fbb = ctx.builder(kFeatures);
  auto hdr = ctx.MakeHeader(kFeatures, body->header() ? body->header()->stamp_ns() : ctx.NowNs());
  msg::FeatureFrameBuilder b(fbb);
  b.add_header(hdr);
  b.add_frame_index(body->frame_index());
  const msg::ArmFeatures l = ToMessage(left), r = ToMessage(right);
  b.add_left(&l);
  b.add_right(&r);
  const msg::FaceFeatures face(f.valid, f.pitch, f.roll, f.yaw);
  b.add_face(&face);
  const msg::HeadAngles head(angles.tracked, angles.pitch, angles.yaw, angles.roll, head_valid,
                             head_pitch, head_tilt);
  b.add_head(&head);
  const features::BodyAxes ax = axes_.Push(features::ComputeBodyAxes(s, arm_opt_.min_tracking));
  const msg::BodyAxes axes(ax.valid, msg::Vec3(ax.up.x(), ax.up.y(), ax.up.z()),
                           msg::Vec3(ax.lateral.x(), ax.lateral.y(), ax.lateral.z()));
  b.add_body(&axes);
  ctx.Emit(kFeatures, b.Finish());
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(SkeletonFeatures);

}  // namespace deixis::ops
