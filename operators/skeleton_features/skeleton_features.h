// skeleton_features: the gesture features of paper section 2.1.1 for both arms and the face.
//
// Inputs
//   body      BodyFrame     one tracked body per frame, 30 Hz
// Outputs
//   features  FeatureFrame  δw θw δp ρp per arm (invalid when a joint is missing or NaN), and the
//                           facial features of eq. 1 on the sampled frames
//                           and the raw head angles (face tracker and skeleton)
// Parameters: the fields of `Options` below, declared once with their ranges and docs in
// skeleton_features.cc (deixis describe, docs/operators.md). F and D of eq. 1 and whether δw is
// normalised by the arm length come from the trained parameter file, so that the features always
// match the models the DTW bank compares them with.
// Profile
//   features:
//     type: skeleton_features
//     params: {gestures: gestures/hupba.yaml}
//     inputs: {body: {topic: body, period_ms: 100}}
//     outputs: {features: features}
#pragma once

#include <string>

#include "graph/operator.h"
#include "operators/gestures/features.h"

namespace deixis::ops {

class SkeletonFeatures final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::BodyFrame> kBody{"body", "tracked body, 30 Hz"};
  static constexpr graph::Output<msg::FeatureFrame> kFeatures{"features",
                                                              "arm and face features per frame"};
  struct Options {
    std::string gestures;
    std::string min_tracking = "inferred";
  };
  static graph::Contract GetContract();

  explicit SkeletonFeatures(const graph::Params& p);
  explicit SkeletonFeatures(const Options& o);
  Status Open(graph::Context& ctx) override;
  Status Process(graph::Context& ctx) override;

 private:
  std::string gestures_path_;
  features::ArmFeatureOptions arm_opt_;
  features::FaceFeatureSampler face_{1, 10.0f};
  features::BodyAxesMedian axes_;  // the body axes published: their median over a second
  uint64_t body_id_ = 0;
};

}  // namespace deixis::ops
