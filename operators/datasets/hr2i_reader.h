// Reader for the Kinect v2 CSV recordings of Canal et al. (../shared/data/hr2i_hupba and
// hr2i_extras; the format is in each folder's PROVENANCE.md). Plain logic, no runtime types.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/body/kinect.h"

namespace deixis::ingest {

struct BodySample {
  kinect::Skeleton skeleton;
  uint64_t body_id = 0;
  kinect::FaceAngles face;  // tracked = false when the recording has no face file or no face
};

struct Recording {
  std::string path;
  bool has_faces = false;
  std::vector<BodySample> frames;
};

// Reads a skeleton CSV (`HuPBA_seqsN.csv`) and, when it exists beside it, the row-aligned face file
// (`HuPBA_seqsN_faces.csv`). A malformed file fails with "FILE:LINE: what".
Status ReadHr2iRecording(const std::string& skeleton_csv, Recording* out);

}  // namespace deixis::ingest
