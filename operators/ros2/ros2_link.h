// The wire to a robot driven the ROS 2 way: geometry_msgs/Twist on `cmd_vel`, nav_msgs/Odometry
// from `odom`, std_msgs/String to the humanoid's text-to-speech and geometry_msgs/PoseStamped to
// its walk (naoqi_driver2's `speech` and `move_base_simple/goal` subscribers), over Cyclone DDS as
// ROS 2's rmw_cyclonedds_cpp puts them on it (topic names with the `rt/` prefix, the DDS type names
// ROS 2 looks for: messages/ros2.idl). The only code that sees these types; the base's control is
// ros2_robot.h's, on a BaseLink, so that it is tested without DDS too.
//
// QoS as ROS 2's defaults for the publishers (reliable, volatile, keep last 10); the odometry is
// read best effort (keep last 10), which matches a reliable or a sensor-data (best-effort)
// publisher alike. The participant takes Cyclone's configuration as a ROS 2 node does (the
// CYCLONEDDS_URI environment variable, else Cyclone's defaults), in ROS_DOMAIN_ID's domain.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "graph/status.h"

namespace deixis::robot {

// A planar pose in the odometry frame (REP 103: x forward, y left, yaw about z up).
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

class BaseLink {
 public:
  virtual ~BaseLink() = default;
  // Twist in the base's frame: forward speed (m/s) and turn rate (rad/s, counter-clockwise).
  virtual ::deixis::Status SendTwist(double forward_m_s, double turn_rad_s) = 0;
  // The newest odometry received since the last call: false when none came.
  virtual bool TakeOdometry(Pose2* latest) = 0;
  virtual ::deixis::Status SendSpeech(const std::string& text) = 0;
  // A goal for the humanoid to walk to (geometry_msgs/PoseStamped, naoqi_driver's
  // `move_base_simple/goal`), relative to where it stands: frame `base_footprint`, x forward,
  // y left (m). Nothing is sent when the link has no such topic.
  virtual ::deixis::Status SendWalkGoal(double forward_m, double left_m) = 0;
};

struct Ros2LinkConfig {
  uint32_t domain = 0;                                                // ROS_DOMAIN_ID
  std::string cmd_vel = "cmd_vel", odom = "odom", speech = "speech";  // ROS names, no rt/
  std::string walk_goal = "move_base_simple/goal";                    // empty: none
};

::deixis::Status OpenRos2Link(const Ros2LinkConfig& c, std::unique_ptr<BaseLink>* out);

}  // namespace deixis::robot
