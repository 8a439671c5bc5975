// The scene of a capture in Foxglove's own schemas (foxglove.SceneUpdate, PointCloud,
// FrameTransform: flatbuffers, from @foxglove/schemas), derived from the raw topics as they are
// recorded, so that the file opens in Foxglove's 3D panel with no plug-in:
//   /viz/skeleton  the tracked body: joints and bones
//   /viz/floor     the floor plane, a 4 m square
//   /viz/pointing  the pointing ray from the hand to the pointed location, and that location
//   /viz/objects   the candidate objects: their floor hulls, boxes and names, the search circle
//   /viz/depth     each depth image as a point cloud (every other pixel)
//   /tf            the sensor's frame "kinect" (y up, z forward) in a z-up "world"
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "graph/capture.h"

namespace deixis::viz {

// Foxglove's binary schemas, by short name ("SceneUpdate"): false when absent.
bool FoxgloveSchema(std::string_view type, const uint8_t** data, size_t* size);

class FoxgloveScene final : public graph::Visualization {
 public:
  void Derive(std::string_view type, const uint8_t* data, int64_t log_ns,
              std::vector<Out>* out) override;
  bool Schema(const std::string& name, std::vector<uint8_t>* bfbs) const override;

 private:
  int64_t last_tf_ns_ = INT64_MIN;
};

}  // namespace deixis::viz
