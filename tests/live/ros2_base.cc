// A stand-in for a ROS 2 wheeled base: what a base driver node does on the wire, with no ROS. It
// reads geometry_msgs/Twist on rt/cmd_vel, integrates it (a unicycle, 200 Hz), and publishes
// nav_msgs/Odometry on rt/odom at 50 Hz; like a real driver it stops by itself when no twist came
// for 0.5 s. It also hears what the humanoid's driver (naoqi_driver2) would: std_msgs/String on
// rt/speech (text to speech) and geometry_msgs/PoseStamped on rt/move_base_simple/goal (a walk).
//
//   ros2_base --domain N --out SUMMARY.json [--dropout-after S --dropout-for D]
//
// --dropout-after S: S seconds after the base first moves, odometry stops for D seconds (a driver
// that hangs, a cable that is cut): the summary says how long after that the twist received was
// zero. On SIGTERM or SIGINT it writes the summary: the final pose, the largest speed, turn rate
// and acceleration it was sent, and the drop-out's figures.
#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "ros2.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  unsigned domain = 0;
  std::string out;
  double dropout_after = -1, dropout_for = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--domain")
      domain = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (a == "--out")
      out = argv[i + 1];
    else if (a == "--dropout-after")
      dropout_after = std::atof(argv[i + 1]);
    else if (a == "--dropout-for")
      dropout_for = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "ros2_base: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(
        stderr,
        "usage: ros2_base --domain N --out SUMMARY.json [--dropout-after S --dropout-for D]\n");
    return 2;
  }
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);

  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  if (p < 0) {
    std::fprintf(stderr, "ros2_base: %s\n", dds_strretcode(p));
    return 1;
  }
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t tw =
      dds_create_topic(p, &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", nullptr, nullptr);
  const dds_entity_t od =
      dds_create_topic(p, &nav_msgs_msg_dds__Odometry__desc, "rt/odom", nullptr, nullptr);
  const dds_entity_t sp =
      dds_create_topic(p, &std_msgs_msg_dds__String__desc, "rt/speech", nullptr, nullptr);
  const dds_entity_t wg = dds_create_topic(p, &geometry_msgs_msg_dds__PoseStamped__desc,
                                           "rt/move_base_simple/goal", nullptr, nullptr);
  const dds_entity_t twist_r = dds_create_reader(p, tw, q, nullptr);
  const dds_entity_t speech_r = dds_create_reader(p, sp, q, nullptr);
  const dds_entity_t walk_r = dds_create_reader(p, wg, q, nullptr);
  const dds_entity_t odom_w = dds_create_writer(p, od, q, nullptr);
  dds_delete_qos(q);
  if (twist_r < 0 || speech_r < 0 || odom_w < 0) {
    std::fprintf(stderr, "ros2_base: cannot create its readers and writer\n");
    return 1;
  }

  double x = 0, y = 0, yaw = 0, v = 0, w = 0, last_twist = -1, moved_at = -1;
  double max_v = 0, max_w = 0, max_accel = 0, prev_v = 0, prev_t = -1;
  double dropout_start = -1, zero_after = -1;
  long twists = 0, odoms = 0;
  std::vector<std::string> said;
  long walks = 0;
  double walk_fwd = 0, walk_left = 0;
  std::string walk_frame;
  const double dt = 1.0 / 200;
  double next = Now(), next_odom = next;
  while (!g_stop.load()) {
    const double t = Now();
    for (;;) {  // every twist received, in order
      void* s[1] = {nullptr};
      dds_sample_info_t info[1];
      if (dds_take(twist_r, s, info, 1, 1) <= 0) break;
      if (info[0].valid_data) {
        const auto* m = static_cast<geometry_msgs_msg_dds__Twist_*>(s[0]);
        v = m->linear.x;
        w = m->angular.z;
        last_twist = t;
        ++twists;
        max_v = std::max(max_v, std::fabs(v));
        max_w = std::max(max_w, std::fabs(w));
        if (prev_t >= 0 && t - prev_t > 1e-3)
          max_accel = std::max(max_accel, std::fabs(v - prev_v) / std::max(t - prev_t, 0.015));
        prev_v = v;
        prev_t = t;
        if (moved_at < 0 && std::fabs(v) > 1e-3) moved_at = t;
        if (dropout_start >= 0 && zero_after < 0 && std::fabs(v) < 1e-6 && std::fabs(w) < 1e-6)
          zero_after = t - dropout_start;
      }
      dds_return_loan(twist_r, s, 1);
    }
    for (;;) {
      void* s[1] = {nullptr};
      dds_sample_info_t info[1];
      if (dds_take(speech_r, s, info, 1, 1) <= 0) break;
      if (info[0].valid_data)
        said.emplace_back(static_cast<std_msgs_msg_dds__String_*>(s[0])->data);
      dds_return_loan(speech_r, s, 1);
    }
    for (;;) {
      void* s[1] = {nullptr};
      dds_sample_info_t info[1];
      if (dds_take(walk_r, s, info, 1, 1) <= 0) break;
      if (info[0].valid_data) {
        const auto* g = static_cast<geometry_msgs_msg_dds__PoseStamped_*>(s[0]);
        walk_fwd = g->pose.position.x;
        walk_left = g->pose.position.y;
        walk_frame = g->header.frame_id;
        ++walks;
      }
      dds_return_loan(walk_r, s, 1);
    }
    if (last_twist >= 0 && t - last_twist > 0.5) v = w = 0;  // the driver's own watchdog
    x += v * std::cos(yaw) * dt;
    y += v * std::sin(yaw) * dt;
    yaw += w * dt;
    if (dropout_after >= 0 && dropout_start < 0 && moved_at >= 0 && t - moved_at >= dropout_after)
      dropout_start = t;
    const bool dropped = dropout_start >= 0 && t - dropout_start < dropout_for;
    if (t >= next_odom) {
      next_odom += 1.0 / 50;
      if (!dropped) {
        nav_msgs_msg_dds__Odometry_ o{};
        const long long ns = static_cast<long long>(t * 1e9);
        o.header.stamp.sec = static_cast<int32_t>(ns / 1000000000);
        o.header.stamp.nanosec = static_cast<uint32_t>(ns % 1000000000);
        o.header.frame_id = const_cast<char*>("odom");
        o.child_frame_id = const_cast<char*>("base_link");
        o.pose.pose.position.x = x;
        o.pose.pose.position.y = y;
        o.pose.pose.orientation.z = std::sin(yaw / 2);
        o.pose.pose.orientation.w = std::cos(yaw / 2);
        o.twist.twist.linear.x = v;
        o.twist.twist.angular.z = w;
        dds_write(odom_w, &o);
        ++odoms;
      }
    }
    next += dt;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next - Now())));
  }
  FILE* f = std::fopen(out.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "ros2_base: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(f,
               "{\"x\": %.4f, \"y\": %.4f, \"yaw\": %.4f, \"twists\": %ld, \"odometry\": %ld, "
               "\"max_speed\": %.4f, \"max_turn\": %.4f, \"max_accel\": %.4f, "
               "\"dropout_started\": %s, \"zero_twist_after_dropout_s\": %.4f, \"said\": %zu, "
               "\"walks\": %ld, \"walk\": [%.4f, %.4f], \"walk_frame\": \"%s\"}\n",
               x, y, yaw, twists, odoms, max_v, max_w, max_accel,
               dropout_start >= 0 ? "true" : "false", zero_after, said.size(), walks, walk_fwd,
               walk_left, walk_frame.c_str());
  std::fclose(f);
  dds_delete(p);
  return 0;
}
