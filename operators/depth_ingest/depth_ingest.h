// depth_ingest: the sensor side. Plays a recording as a live 30 Hz stream.
//
// Sources: `recording` plays a Kinect v2 skeleton CSV of ../shared/data (hr2i_hupba, hr2i_extras)
// with its face file at `rate_hz`, stamping each frame with the clock (so downstream latencies are
// measured from the moment a frame "arrives"); these recordings have no depth images, so `depth`
// stays silent with them. `sim` plays a scenario (profiles/scenarios): the simulated person
// (sim_body.h) at `rate_hz` and 512x424 depth frames of the floor and the objects at
// `depth_rate_hz`, with Kinect v2 intrinsics and depth noise growing with the square of the
// distance (the person is not in the depth images yet).
//
// Inputs
//   (none: a source)
// Outputs
//   body   BodyFrame   one body per frame, joints in Kinect v2 order, face angles in degrees
//   depth  DepthFrame  512x424 depth images in millimetres (when the source has them)
// Parameters
//   source         string  recording or sim
//   path           path    the recording (relative paths: from the profile's folder)
//   scenario       path    the scenario (source sim)
//   depth_rate_hz  double  depth frames per second (source sim)
//   rate_hz  double  frames per second
//   loop     bool    start again at the end instead of ending the stream
// Profile
//   ingest:
//     type: depth_ingest
//     params: {source: recording, path: ../../shared/data/hr2i_hupba/HuPBA_seqs10.csv}
//     outputs: {body: body, depth: depth}
#pragma once

#include "graph/operator.h"
#include <memory>

#include "operators/depth_ingest/hr2i_reader.h"
#include "operators/depth_ingest/scenario.h"

namespace deixis::ops {

class DepthIngest final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::BodyFrame> kBody{"body", "tracked body, one per frame"};
  static constexpr graph::Output<msg::DepthFrame> kDepth{"depth", "depth image, millimetres"};
  static graph::Contract GetContract();

  explicit DepthIngest(const graph::Params& p);
  Status Open(graph::Context& ctx) override;
  Status OnTimer(graph::Context& ctx) override;

 private:
  void EmitBody(graph::Context& ctx, const ingest::BodySample& s, int64_t now);
  void EmitDepth(graph::Context& ctx, int64_t now);
  std::string source_, path_, scenario_path_;
  double rate_hz_, depth_rate_hz_;
  sim::Scenario scenario_;
  std::unique_ptr<sim::BodySim> body_;
  std::vector<uint16_t> scene_, noisy_;
  uint64_t noise_state_ = 0x9E3779B97F4A7C15ull;
  bool loop_;
  ingest::Recording rec_;
  size_t next_ = 0;
  uint32_t frame_index_ = 0;
  int64_t t0_ = 0;
};

}  // namespace deixis::ops
