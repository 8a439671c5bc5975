// skeleton_features: the gesture features of paper section 2.1.1 for both arms and the face.
//
// Inputs
//   body      BodyFrame     one tracked body per frame, 30 Hz
// Outputs
//   features  FeatureFrame  δw θw δp ρp per arm (invalid when a joint is missing or NaN), and the
//                           facial features of eq. 1 on the sampled frames
// Parameters
//   normalize_wave_distance  bool   δw divided by the arm length (default false: the paper's)
//   min_tracking             string joints must be at least `inferred` or `tracked`
//   face_every_f             int    F of eq. 1: one frame out of every F is sampled (frames)
//   face_threshold_deg       double D of eq. 1: smallest change that counts (degrees)
// Profile
//   features:
//     type: skeleton_features
//     params: {face_every_f: 5, face_threshold_deg: 10}
//     inputs: {body: {topic: body, period_ms: 100}}
//     outputs: {features: features}
#pragma once

#include "graph/operator.h"
#include "operators/skeleton_features/features.h"

namespace deixis::ops {

class SkeletonFeatures final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::BodyFrame> kBody{"body", "tracked body, 30 Hz"};
  static constexpr graph::Output<msg::FeatureFrame> kFeatures{"features",
                                                               "arm and face features per frame"};
  static graph::Contract GetContract();

  explicit SkeletonFeatures(const graph::Params& p);
  Status Process(graph::Context& ctx) override;

 private:
  features::ArmFeatureOptions arm_opt_;
  features::FaceFeatureSampler face_;
  uint64_t body_id_ = 0;
};

}  // namespace deixis::ops
