// Body trackers' joint layouts mapped onto the Kinect v2 body model the features use (kinect.h).
//
// A tracker gives its joints in its own order and frame; deixis works in Kinect v2 camera space
// (metres, +x to the sensor's left, +y up, +z forward out of the sensor: right-handed). These are
// the layouts a tracker may feed (deploy/tracker/deixis_tracker.h takes the same numbers):
//
//  - Kinect v1 (20 joints, the Kinect for Windows SDK 1.x NUI_SKELETON_POSITION_INDEX order,
//    HipCenter 0 ... FootRight 19; also OpenNI/NiTE through that mapping): each joint to the v2
//    joint of the same name, ShoulderCenter to Neck and SpineShoulder, Spine to SpineMid; HandTip
//    and Thumb (v2 only) not tracked.
//  - Kinect v2 (25, JointType order): as it is.
//  - Azure Kinect / Orbbec body tracking (32, k4abt_joint_id_t of Body Tracking SDK 1.x: PELVIS 0,
//    SPINE_NAVEL, SPINE_CHEST, NECK, CLAVICLE_LEFT, SHOULDER_LEFT, ELBOW_LEFT, WRIST_LEFT,
//    HAND_LEFT, HANDTIP_LEFT, THUMB_LEFT, CLAVICLE_RIGHT ... THUMB_RIGHT 17, HIP_LEFT, KNEE_LEFT,
//    ANKLE_LEFT, FOOT_LEFT, HIP_RIGHT ... FOOT_RIGHT 25, HEAD, NOSE, EYE_LEFT, EAR_LEFT, EYE_RIGHT,
//    EAR_RIGHT 31): PELVIS to SpineBase, SPINE_NAVEL to SpineMid, NECK to Neck, SPINE_CHEST to
//    SpineShoulder, the limbs by name; clavicles, nose, eyes and ears unused.
//  - COCO-17 keypoints lifted to 3D (nose, eyes, ears, shoulders, elbows, wrists, hips, knees,
//    ankles): no spine and no hands, so the Head is the middle of the ears (or the nose), Neck and
//    SpineShoulder the middle of the shoulders, SpineBase the middle of the hips, SpineMid between
//    the two, each hand its wrist, each foot its ankle, all Inferred (made, not seen).
//  - MediaPipe Pose's 33 landmarks (nose 0 ... right_foot_index 32): as COCO for the trunk and
//    head, each hand the middle of its index and pinky knuckles, HandTip the index, Thumb the
//    thumb, feet the foot indices. MediaPipe's world landmarks are centred on the hips: add the
//    person's position in the camera (e.g. the depth under the hips) before feeding them.
//
// Every layout's left and right are the person's own, as in Kinect v2.
#pragma once

#include <cstdint>
#include <string_view>

#include "graph/status.h"
#include "operators/body/kinect.h"

namespace deixis::kinect {

enum class Layout : int {
  kKinectV1 = 0,
  kKinectV2 = 1,
  kAzureKinect = 2,
  kCoco17 = 3,
  kMediaPipe33 = 4,
};
int JointCountOf(Layout l);         // 20, 25, 32, 17, 33; 0 for a value that is no layout
std::string_view NameOf(Layout l);  // "kinect_v1" ... "mediapipe33"

// How a tracker's coordinates are given: Kinect's camera space, or the optical frame of OpenCV,
// the Azure Kinect and Orbbec SDKs and most RGB-D pose estimators (+x right, +y down, +z forward;
// turned into Kinect's by negating x and y: the same right-handed frame, rotated 180° about z).
enum class Axes : int { kKinect = 0, kOptical = 1 };

// One joint as a tracker gives it: a position in its frame and units, and its confidence in
// [0, 1]: 0 (or a non-finite coordinate) not seen, below 0.5 inferred, 0.5 and above tracked.
struct TrackerJoint {
  float x, y, z;
  float confidence;
};

// The joints of one body in `layout` (exactly JointCountOf(layout) of them), in `axes` and
// `metres_per_unit` (1 for metres, 0.001 for millimetres), as a Kinect v2 skeleton. A joint not
// seen, or made from joints not all seen, is NotTracked with NaN coordinates. InvalidArgument for
// an unknown layout or axes, a wrong count, or a unit that is not a finite positive number.
Status SkeletonFromLayout(Layout layout, Axes axes, float metres_per_unit,
                          const TrackerJoint* joints, int count, Skeleton* out);

}  // namespace deixis::kinect
