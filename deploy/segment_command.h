// `deixis segment CLOUD`: the segmentation of one PCD file or depth image (DESIGN.md section 9).
#pragma once

#include <string>

namespace deixis::cli {

struct SegmentArgs {
  std::string cloud, target, json, intrinsics;
  double radius = 0.55, tolerance = 0.02, max_tilt = 90, threshold = 0.015;
  int min_points = 50;
};
int Segment(const SegmentArgs& a);

}  // namespace deixis::cli
