// A ray-cast depth image of a floor and boxes standing on it: the known geometry the segmentation
// tests and benchmarks measure against (and a start for the simulator's depth rendering).
#pragma once

#include <cstdint>
#include <vector>

#include "operators/geometry/geometry.h"

namespace deixis::seg {

struct Box {
  Eigen::Vector3f lo, hi;  // axis-aligned, camera space
};

// A box of footprint sx x sz and height h standing on the floor y = −floor_height at (x, z).
Box BoxOnFloor(float x, float z, float sx, float sz, float h, float floor_height);

// An upright cylinder (a can, a bottle): axis along y through (x, z), from y0 to y1.
struct Cylinder {
  float x, z, radius, y0, y1;
};

// A cylinder of radius r and height h standing on the floor y = −floor_height at (x, z).
Cylinder CylinderOnFloor(float x, float z, float r, float h, float floor_height);

// Depth in millimetres (0: nothing within 8 m) of a width x height image with intrinsics `k`,
// of the floor `floor_height` below the sensor, tilted by `tilt_deg` about x, and the boxes
// (and cylinders).
std::vector<uint16_t> RenderBoxes(int width, int height, const Intrinsics& k, float floor_height,
                                  const std::vector<Box>& boxes, float tilt_deg = 0,
                                  const std::vector<Cylinder>& cylinders = {});

// A draw of about N(0, 1) from a xorshift state (the sum of four uniforms, scaled): cheap and the
// same on every machine, so simulated frames are byte-equal for a seed.
float NearNormal(uint64_t* state);

// Kinect v2 depth noise on a depth image in place: about 1.5 mm at 1 m, growing with the square of
// the distance (0 stays 0).
void AddKinectV2Noise(std::vector<uint16_t>* depth_mm, uint64_t* state);

}  // namespace deixis::seg
