// A ray-cast depth image of a floor and boxes standing on it: the known geometry the segmentation
// tests and benchmarks measure against (and a start for the simulator's depth rendering).
#pragma once

#include <cstdint>
#include <vector>

#include "operators/cluster_segmenter/geometry.h"

namespace deixis::seg {

struct Box {
  Eigen::Vector3f lo, hi;  // axis-aligned, camera space
};

// A box of footprint sx x sz and height h standing on the floor y = −floor_height at (x, z).
Box BoxOnFloor(float x, float z, float sx, float sz, float h, float floor_height);

// Depth in millimetres (0: nothing within 8 m) of a width x height image with intrinsics `k`,
// of the floor `floor_height` below the sensor, tilted by `tilt_deg` about x, and the boxes.
std::vector<uint16_t> RenderBoxes(int width, int height, const Intrinsics& k, float floor_height,
                                  const std::vector<Box>& boxes, float tilt_deg = 0);

}  // namespace deixis::seg
