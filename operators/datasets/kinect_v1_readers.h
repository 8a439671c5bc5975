// Readers for two Kinect v1 (20-joint) datasets of ../shared/data, mapped onto the Kinect v2
// joints the features need, and resampled to the 30 Hz the recognisers and models use.
//
// Joint mapping (v1 -> v2): HipCenter -> SpineBase, Spine -> SpineMid, ShoulderCenter -> Neck and
// SpineShoulder, Head, the shoulders, elbows, wrists, hands, hips, knees, ankles and feet to the
// joints of the same name; HandTip and Thumb (v2 only) are NotTracked. Kinect v1's ShoulderCenter
// sits a few centimetres below v2's Neck, so δw reads slightly longer on these data.
#pragma once

#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/datasets/hr2i_reader.h"

namespace deixis::ingest {

// UTKinect-Action3D `joints_sSS_eEE.txt`: one row per kept frame, column 1 the frame number
// (30 Hz numbering, rows at 7-15 Hz with repeats). Returns frames interpolated onto every frame
// number from the first row's to the last row's (a repeated number keeps its last row), so the
// stream is at 30 Hz and frame k of it is frame number first + k. `first_frame` receives that.
Status ReadUtKinectJoints(const std::string& path, Recording* out, int* first_frame);

// MSR Action3D `aAA_sSS_eEE_skeleton3D.txt`: 20 lines of `x y z c` per frame at 15 fps. Returns
// the clip at 30 Hz (a frame interpolated between each pair).
Status ReadMsrAction3D(const std::string& path, Recording* out);

}  // namespace deixis::ingest
