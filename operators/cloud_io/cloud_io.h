// Point clouds and depth images from files (../shared/data/mosd_tabletop, pcl_floor_scenes),
// converted to the sensor camera space deixis uses (metres, y up, z forward). PCD files are read
// with PCL (all its encodings, binary_compressed included); depth TIFFs with libtiff.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "graph/status.h"

namespace deixis::ingest {

struct Cloud {
  int width = 0, height = 0;            // height 1 when unorganized
  std::vector<Eigen::Vector3f> points;  // NaN where invalid (organized clouds keep them)
  std::vector<uint32_t> labels;         // per point when the file has a `label` field
};

// PCD clouds are in the optical frame (y down); y is negated on loading.
Status LoadPcd(const std::string& path, Cloud* out);

// A 16-bit depth TIFF in millimetres (0 = invalid), and the pinhole intrinsics to back-project it.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<uint16_t> depth_mm;
};
Status LoadDepthTiff(const std::string& path, DepthImage* out);

}  // namespace deixis::ingest
