#include "operators/ros2/ros2_link.h"

#include <dds/dds.h>
#include <fmt/format.h>

#include <cmath>

#include "ros2.h"  // idlc's C types of messages/ros2.idl

namespace deixis::robot {
namespace {

Status DdsFailed(const std::string& what, dds_return_t rc) {
  return Internal(fmt::format("ROS 2 link: {}: {}", what, dds_strretcode(rc)));
}

class Ros2Link final : public BaseLink {
 public:
  ~Ros2Link() override {
    if (participant_ > 0) dds_delete(participant_);
  }

  Status Open(const Ros2LinkConfig& c) {
    participant_ = dds_create_participant(c.domain, nullptr, nullptr);
    if (participant_ < 0) return DdsFailed("creating the participant", participant_);
    dds_qos_t* reliable = dds_create_qos();
    dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(reliable, DDS_DURABILITY_VOLATILE);
    dds_qset_history(reliable, DDS_HISTORY_KEEP_LAST, 10);
    dds_qos_t* best_effort = dds_create_qos();
    dds_qset_reliability(best_effort, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(best_effort, DDS_DURABILITY_VOLATILE);
    dds_qset_history(best_effort, DDS_HISTORY_KEEP_LAST, 10);
    Status st = OkStatus();
    auto topic = [&](const std::string& name, const dds_topic_descriptor_t* d) {
      const dds_entity_t t =
          dds_create_topic(participant_, d, ("rt/" + name).c_str(), nullptr, nullptr);
      if (t < 0 && st.ok()) st = DdsFailed(fmt::format("creating topic rt/{}", name), t);
      return t;
    };
    const dds_entity_t tw = topic(c.cmd_vel, &geometry_msgs_msg_dds__Twist__desc);
    const dds_entity_t od = topic(c.odom, &nav_msgs_msg_dds__Odometry__desc);
    const dds_entity_t sp = topic(c.speech, &std_msgs_msg_dds__String__desc);
    const dds_entity_t wg =
        c.walk_goal.empty() ? 0 : topic(c.walk_goal, &geometry_msgs_msg_dds__PoseStamped__desc);
    if (st.ok()) {
      twist_ = dds_create_writer(participant_, tw, reliable, nullptr);
      speech_ = dds_create_writer(participant_, sp, reliable, nullptr);
      odom_ = dds_create_reader(participant_, od, best_effort, nullptr);
      if (wg > 0) walk_ = dds_create_writer(participant_, wg, reliable, nullptr);
      for (dds_entity_t e : {twist_, speech_, odom_, walk_})
        if (e < 0 && st.ok()) st = DdsFailed("creating a reader or writer", e);
    }
    dds_delete_qos(reliable);
    dds_delete_qos(best_effort);
    return st;
  }

  Status SendTwist(double v, double w) override {
    geometry_msgs_msg_dds__Twist_ t{};
    t.linear.x = v;
    t.angular.z = w;
    if (dds_return_t rc = dds_write(twist_, &t); rc != DDS_RETCODE_OK)
      return DdsFailed("writing cmd_vel", rc);
    return OkStatus();
  }

  bool TakeOdometry(Pose2* latest) override {
    bool any = false;
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info[1];
      const dds_return_t n = dds_take(odom_, samples, info, 1, 1);
      if (n <= 0) break;
      const auto* o = static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[0]);
      if (info[0].valid_data) {
        const auto& p = o->pose.pose;
        const double yaw = std::atan2(
            2.0 * (p.orientation.w * p.orientation.z + p.orientation.x * p.orientation.y),
            1.0 - 2.0 * (p.orientation.y * p.orientation.y + p.orientation.z * p.orientation.z));
        if (std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(yaw)) {
          *latest = {p.position.x, p.position.y, yaw};
          any = true;
        }
      }
      dds_return_loan(odom_, samples, n);
    }
    return any;
  }

  Status SendWalkGoal(double forward, double left) override {
    if (walk_ == 0) return OkStatus();
    geometry_msgs_msg_dds__PoseStamped_ g{};
    g.header.frame_id = const_cast<char*>("base_footprint");
    g.pose.position.x = forward;
    g.pose.position.y = left;
    g.pose.orientation.w = 1;
    if (dds_return_t rc = dds_write(walk_, &g); rc != DDS_RETCODE_OK)
      return DdsFailed("writing the walk goal", rc);
    return OkStatus();
  }

  Status SendSpeech(const std::string& text) override {
    std_msgs_msg_dds__String_ s{};
    s.data = const_cast<char*>(text.c_str());
    if (dds_return_t rc = dds_write(speech_, &s); rc != DDS_RETCODE_OK)
      return DdsFailed("writing speech", rc);
    return OkStatus();
  }

 private:
  dds_entity_t participant_ = 0, twist_ = 0, speech_ = 0, odom_ = 0, walk_ = 0;
};

}  // namespace

::deixis::Status OpenRos2Link(const Ros2LinkConfig& c, std::unique_ptr<BaseLink>* out) {
  auto link = std::make_unique<Ros2Link>();
  DEIXIS_RETURN_IF_ERROR(link->Open(c));
  *out = std::move(link);
  return OkStatus();
}

}  // namespace deixis::robot
