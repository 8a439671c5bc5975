// Every tracker layout onto the Kinect v2 body model: joints by name, frames, units, confidences.
#include "operators/body/joint_layouts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace deixis::kinect {
namespace {

std::vector<TrackerJoint> Numbered(int n, float confidence = 1.0f) {
  std::vector<TrackerJoint> j(n);
  for (int i = 0; i < n; ++i) j[i] = {0.01f * i, 1 + 0.01f * i, 2 + 0.01f * i, confidence};
  return j;
}

void ExpectAt(const Skeleton& s, int joint, Eigen::Vector3f p, Tracking state) {
  EXPECT_EQ(s.tracking[joint], state) << joint;
  EXPECT_NEAR((s.joint[joint] - p).norm(), 0.0f, 1e-5f)
      << joint << ": " << s.joint[joint].transpose();
}

TEST(JointLayouts, KinectV2IsTakenAsItIs) {
  auto j = Numbered(25);
  j[3].confidence = 0.25f;  // Inferred, as Kinect's TrackingState 1 is fed
  j[7].confidence = 0.0f;   // not tracked
  Skeleton s;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, 1.0f, j.data(), 25, &s).ok());
  EXPECT_TRUE(s.tracked);
  ExpectAt(s, kHandRight, {0.11f, 1.11f, 2.11f}, Tracking::kTracked);
  ExpectAt(s, kHead, {0.03f, 1.03f, 2.03f}, Tracking::kInferred);
  EXPECT_EQ(s.tracking[kHandLeft], Tracking::kNotTracked);
  EXPECT_FALSE(s.joint[kHandLeft].allFinite());
}

TEST(JointLayouts, KinectV1ShoulderCenterIsTheNeckAndTheSpineShoulder) {
  auto j = Numbered(20);
  Skeleton s;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kKinectV1, Axes::kKinect, 1.0f, j.data(), 20, &s).ok());
  ExpectAt(s, kSpineBase, {0, 1, 2}, Tracking::kTracked);             // HipCenter
  ExpectAt(s, kSpineMid, {0.01f, 1.01f, 2.01f}, Tracking::kTracked);  // Spine
  ExpectAt(s, kNeck, {0.02f, 1.02f, 2.02f}, Tracking::kTracked);      // ShoulderCenter
  ExpectAt(s, kSpineShoulder, {0.02f, 1.02f, 2.02f}, Tracking::kTracked);
  ExpectAt(s, kHandRight, {0.11f, 1.11f, 2.11f}, Tracking::kTracked);
  ExpectAt(s, kFootRight, {0.19f, 1.19f, 2.19f}, Tracking::kTracked);
  EXPECT_EQ(s.tracking[kHandTipLeft], Tracking::kNotTracked);  // v2 only
  EXPECT_EQ(s.tracking[kThumbRight], Tracking::kNotTracked);
}

TEST(JointLayouts, AzureKinectMillimetresInTheOpticalFrameBecomeKinectMetres) {
  std::vector<TrackerJoint> j(32);
  for (int i = 0; i < 32; ++i) j[i] = {10.0f * i, 1000 + 10.0f * i, 2000 + 10.0f * i, 1.0f};
  j[15] = {300.0f, -400.0f, 2000.0f, 1.0f};  // HAND_RIGHT: 0.3 m right, 0.4 m up, 2 m out
  Skeleton s;
  ASSERT_TRUE(
      SkeletonFromLayout(Layout::kAzureKinect, Axes::kOptical, 0.001f, j.data(), 32, &s).ok());
  // Kinect's +x is the sensor's left (the optical frame's -x), +y up (its -y).
  ExpectAt(s, kHandRight, {-0.3f, 0.4f, 2.0f}, Tracking::kTracked);
  ExpectAt(s, kSpineBase, {0, -1, 2}, Tracking::kTracked);                   // PELVIS 0
  ExpectAt(s, kSpineShoulder, {-0.02f, -1.02f, 2.02f}, Tracking::kTracked);  // SPINE_CHEST 2
  ExpectAt(s, kNeck, {-0.03f, -1.03f, 2.03f}, Tracking::kTracked);           // NECK 3
  ExpectAt(s, kShoulderLeft, {-0.05f, -1.05f, 2.05f}, Tracking::kTracked);   // SHOULDER_LEFT 5
  ExpectAt(s, kHead, {-0.26f, -1.26f, 2.26f}, Tracking::kTracked);           // HEAD 26
  ExpectAt(s, kFootRight, {-0.25f, -1.25f, 2.25f}, Tracking::kTracked);      // FOOT_RIGHT 25
}

TEST(JointLayouts, CocoMakesTheTrunkFromShouldersHipsAndEarsAndMarksItInferred) {
  std::vector<TrackerJoint> j(17, TrackerJoint{0, 0, 2, 1.0f});
  j[3] = {0.1f, 1.6f, 2.0f, 0.9f};   // left ear
  j[4] = {-0.1f, 1.6f, 2.0f, 0.9f};  // right ear
  j[5] = {0.2f, 1.4f, 2.0f, 0.9f};   // left shoulder
  j[6] = {-0.2f, 1.4f, 2.1f, 0.9f};  // right shoulder
  j[11] = {0.1f, 0.9f, 2.0f, 0.9f};  // left hip
  j[12] = {-0.1f, 0.9f, 2.0f, 0.9f};
  j[10] = {-0.3f, 1.0f, 1.8f, 0.9f};  // right wrist
  Skeleton s;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kCoco17, Axes::kKinect, 1.0f, j.data(), 17, &s).ok());
  ExpectAt(s, kHead, {0, 1.6f, 2.0f}, Tracking::kInferred);
  ExpectAt(s, kNeck, {0, 1.4f, 2.05f}, Tracking::kInferred);
  ExpectAt(s, kSpineBase, {0, 0.9f, 2.0f}, Tracking::kInferred);
  ExpectAt(s, kSpineMid, {0, 1.15f, 2.025f}, Tracking::kInferred);
  ExpectAt(s, kShoulderRight, {-0.2f, 1.4f, 2.1f}, Tracking::kTracked);
  ExpectAt(s, kWristRight, {-0.3f, 1.0f, 1.8f}, Tracking::kTracked);
  ExpectAt(s, kHandRight, {-0.3f, 1.0f, 1.8f}, Tracking::kInferred);  // the wrist stands in
  // Without the ears the nose is the head; without one shoulder there is no neck.
  j[3].confidence = 0;
  j[0] = {0, 1.55f, 1.9f, 0.8f};
  j[5].confidence = 0;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kCoco17, Axes::kKinect, 1.0f, j.data(), 17, &s).ok());
  ExpectAt(s, kHead, {0, 1.55f, 1.9f}, Tracking::kInferred);
  EXPECT_EQ(s.tracking[kNeck], Tracking::kNotTracked);
  EXPECT_EQ(s.tracking[kSpineMid], Tracking::kNotTracked);
}

TEST(JointLayouts, MediaPipeHandIsBetweenTheIndexAndPinkyKnuckles) {
  std::vector<TrackerJoint> j(33, TrackerJoint{0, 0, 2, 0.9f});
  j[20] = {-0.40f, 1.2f, 1.7f, 0.9f};    // right index
  j[18] = {-0.36f, 1.1f, 1.7f, 0.9f};    // right pinky
  j[22] = {-0.35f, 1.15f, 1.75f, 0.3f};  // right thumb, low confidence
  Skeleton s;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kMediaPipe33, Axes::kKinect, 1.0f, j.data(), 33, &s).ok());
  ExpectAt(s, kHandRight, {-0.38f, 1.15f, 1.7f}, Tracking::kInferred);
  ExpectAt(s, kHandTipRight, {-0.40f, 1.2f, 1.7f}, Tracking::kTracked);
  ExpectAt(s, kThumbRight, {-0.35f, 1.15f, 1.75f}, Tracking::kInferred);
}

TEST(JointLayouts, NonFiniteOrAbsurdJointsAreNotSeenAndBadCallsAreRefused) {
  auto j = Numbered(25);
  j[11].x = std::nanf("");
  j[10].z = 1e30f;
  Skeleton s;
  ASSERT_TRUE(SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, 1.0f, j.data(), 25, &s).ok());
  EXPECT_EQ(s.tracking[kHandRight], Tracking::kNotTracked);
  EXPECT_EQ(s.tracking[kWristRight], Tracking::kNotTracked);
  EXPECT_FALSE(SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, 1.0f, j.data(), 20, &s).ok());
  EXPECT_FALSE(
      SkeletonFromLayout(static_cast<Layout>(9), Axes::kKinect, 1.0f, j.data(), 25, &s).ok());
  EXPECT_FALSE(
      SkeletonFromLayout(Layout::kKinectV2, static_cast<Axes>(5), 1.0f, j.data(), 25, &s).ok());
  EXPECT_FALSE(SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, 0.0f, j.data(), 25, &s).ok());
  EXPECT_FALSE(
      SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, std::nanf(""), j.data(), 25, &s).ok());
  EXPECT_FALSE(SkeletonFromLayout(Layout::kKinectV2, Axes::kKinect, 1.0f, nullptr, 25, &s).ok());
}

}  // namespace
}  // namespace deixis::kinect
