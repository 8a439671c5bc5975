// depth_ingest: the sensor side. Plays a recording as a live 30 Hz stream.
//
// Sources: `recording` plays a Kinect v2 skeleton CSV of ../shared/data (hr2i_hupba, hr2i_extras)
// with its face file at `rate_hz`, stamping each frame with the clock (so downstream latencies are
// measured from the moment a frame "arrives"). These recordings have no depth images, so `depth`
// stays silent with them. (The simulator, `sim`, is not built yet.)
//
// Inputs
//   (none: a source)
// Outputs
//   body   BodyFrame   one body per frame, joints in Kinect v2 order, face angles in degrees
//   depth  DepthFrame  512x424 depth images in millimetres (when the source has them)
// Parameters
//   source   string  recording
//   path     path    the recording (relative paths: from the profile's folder)
//   rate_hz  double  frames per second
//   loop     bool    start again at the end instead of ending the stream
// Profile
//   ingest:
//     type: depth_ingest
//     params: {source: recording, path: ../../shared/data/hr2i_hupba/HuPBA_seqs10.csv}
//     outputs: {body: body, depth: depth}
#pragma once

#include "graph/operator.h"
#include "operators/depth_ingest/hr2i_reader.h"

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
  std::string path_;
  double rate_hz_;
  bool loop_;
  ingest::Recording rec_;
  size_t next_ = 0;
  uint32_t frame_index_ = 0;
  int64_t t0_ = 0;
};

}  // namespace deixis::ops
