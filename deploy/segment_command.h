// `deixis segment CLOUD`: the segmentation of one PCD file or depth image, and `deixis
// segment-score DIR`: both methods scored on a folder of labelled mOSD scenes (DESIGN.md section
// 9).
#pragma once

#include <string>

namespace deixis::cli {

struct SegmentArgs {
  std::string cloud, target, json, intrinsics, method = "organized";
  double radius = 0.55, tolerance = 0.02, max_tilt = 90, threshold = 0.015, concave_deg = 25;
  int min_points = 50;
};
int Segment(const SegmentArgs& a);

struct SegmentScoreArgs {
  std::string dir, method = "both", categories, json;
  double concave_deg = 25;
  bool per_scene = false;
  bool held_out = false;  // also the organized method with its parameters chosen without each scene
};
int SegmentScore(const SegmentScoreArgs& a);

}  // namespace deixis::cli
