// The simulated person in the depth image: the body as capsules (head, trunk, arms, legs) around
// its skeleton, ray-cast into a depth image that already holds the floor and the objects, keeping
// the nearest surface. Plain logic.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "operators/body/kinect.h"
#include "operators/geometry/geometry.h"

namespace deixis::sim {

// Draws the body of a person `height_m` tall with joints `j` (camera space) into `depth_mm`
// (width x height, millimetres, 0 = nothing), where it is nearer than what is there.
// Returns the number of pixels the person covers.
int RenderBody(const std::array<Eigen::Vector3f, kinect::kJointCount>& j, float height_m,
               const seg::Intrinsics& k, int width, int height, std::vector<uint16_t>* depth_mm);

}  // namespace deixis::sim
