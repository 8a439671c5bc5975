#include "operators/actuation/actuation.h"

#include <fmt/format.h>

#include <filesystem>

#include "graph/options.h"
#include "graph/registry.h"
#include "operators/actuation/ros2_robot.h"
#include "operators/speech/speech.h"

namespace deixis::ops {

namespace {
using Options = Actuation::Options;
const graph::OptionsSpec<Options>& Spec() {
  static const auto* s =
      &(new graph::OptionsSpec<Options>())
           ->String("backend", &Options::backend, {"sim", "ros2"},
                    "the robot backend (ros2: a base on cmd_vel and odom, the humanoid simulated)")
           .Double("max_goal_distance_m", &Options::max_goal_distance_m, 0.1, 50.0, "m",
                   "goals further than this are refused")
           .Double("max_base_speed_m_s", &Options::max_base_speed_m_s, 0.05, 2.0, "m/s",
                   "the base never drives faster")
           .String("speech_out", &Options::speech_out, {"auto", "device", "wav", "none"},
                   "where the robot's Says are spoken")
           .Path("speech_dir", &Options::speech_dir,
                 "the WAV files of the Says (speech_out wav, or auto without a sound card)")
           .Int("ros2_domain", &Options::ros2_domain, 0, 232, "", "backend ros2: ROS_DOMAIN_ID")
           .String("ros2_cmd_vel", &Options::ros2_cmd_vel, {},
                   "backend ros2: the base's geometry_msgs/Twist topic (rt/ is added)")
           .String("ros2_odom", &Options::ros2_odom, {},
                   "backend ros2: the base's nav_msgs/Odometry topic")
           .String("ros2_speech", &Options::ros2_speech, {},
                   "backend ros2: the humanoid's text-to-speech std_msgs/String topic")
           .String("ros2_walk_goal", &Options::ros2_walk_goal, {},
                   "backend ros2: the humanoid's walk goal geometry_msgs/PoseStamped topic "
                   "(empty: none)")
           .Double("base_accel_m_s2", &Options::base_accel_m_s2, 0.05, 5.0, "m/s²",
                   "backend ros2: the base's speed changes no faster")
           .Double("max_turn_rad_s", &Options::max_turn_rad_s, 0.05, 5.0, "rad/s",
                   "backend ros2: the base never turns faster")
           .Double("goal_tolerance_m", &Options::goal_tolerance_m, 0.005, 1.0, "m",
                   "backend ros2: a drive is done this near its goal")
           .Double("odom_timeout_ms", &Options::odom_timeout_ms, 10.0, 5000.0, "ms",
                   "backend ros2: older odometry stops the base (zero twist)");
  return *s;
}
}  // namespace

graph::Contract Actuation::GetContract() {
  return graph::ContractBuilder("actuation", "paper 2.2: the robots do what the dialogue decided")
      .In(kCommands)
      .Out(kStatus)
      .Options(Spec())
      .Build();
}

Actuation::Actuation(const graph::Params& p) : Actuation(Spec().From(p)) {}

Actuation::Actuation(const Options& o) : speech_out_(o.speech_out), speech_dir_(o.speech_dir) {
  if (speech_out_ == "auto")
    speech_out_ = speech::AudioDevicePresent() ? "device" : speech_dir_.empty() ? "none" : "wav";
  robot::Limits l;
  l.max_goal_distance_m = static_cast<float>(o.max_goal_distance_m);
  l.max_base_speed_m_s = static_cast<float>(o.max_base_speed_m_s);
  options_ = o;
  if (o.backend == "sim") backend_ = std::make_unique<robot::SimRobot>(l);
  robot::GuardLimits g;
  g.workspace_m = l.max_goal_distance_m;
  guard_ = robot::CommandGuard(g);
}

// The ROS 2 backend joins its DDS domain at Open, where a failure is a clear error at start.
Status Actuation::Open(graph::Context&) {
  if (backend_ != nullptr) return OkStatus();
  robot::Ros2LinkConfig c;
  c.domain = static_cast<uint32_t>(options_.ros2_domain);
  c.cmd_vel = options_.ros2_cmd_vel;
  c.odom = options_.ros2_odom;
  c.speech = options_.ros2_speech;
  c.walk_goal = options_.ros2_walk_goal;
  std::unique_ptr<robot::BaseLink> link;
  DEIXIS_RETURN_IF_ERROR(robot::OpenRos2Link(c, &link));
  robot::Ros2Limits r;
  r.max_speed_m_s = options_.max_base_speed_m_s;
  r.accel_m_s2 = options_.base_accel_m_s2;
  r.max_turn_rad_s = options_.max_turn_rad_s;
  r.goal_tolerance_m = options_.goal_tolerance_m;
  r.odom_timeout_s = options_.odom_timeout_ms / 1e3;
  robot::Limits l;
  l.max_goal_distance_m = static_cast<float>(options_.max_goal_distance_m);
  l.max_base_speed_m_s = static_cast<float>(options_.max_base_speed_m_s);
  backend_ = std::make_unique<robot::Ros2Robot>(std::move(link), r, l);
  return OkStatus();
}

void Actuation::Publish(graph::Context& ctx) {
  for (const auto& s : out_) {
    auto& fbb = ctx.builder(kStatus);
    auto detail = s.detail.empty() ? 0 : fbb.CreateString(s.detail);
    auto hdr = ctx.MakeHeader(kStatus, s.at_ns);
    // A refused unknown action echoes the value received, so that its sender sees which.
    const msg::RobotAction action =
        s.raw_action >= 0 ? static_cast<msg::RobotAction>(s.raw_action) : robot::ToMessage(s.kind);
    ctx.Emit(kStatus, msg::CreateRobotStatus(fbb, hdr, s.command_id, action,
                                             robot::ToMessage(s.state), s.progress, detail));
  }
  out_.clear();
  const int64_t next = backend_->NextEventNs();
  if (next >= 0 && next != scheduled_) {
    ctx.ScheduleAt(next);
    scheduled_ = next;
  }
}

Status Actuation::Process(graph::Context& ctx) {
  const msg::RobotCommand* c = ctx.Get(kCommands);
  if (c == nullptr) return OkStatus();
  backend_->Advance(ctx.NowNs(), &out_);
  // Checked where it enters (command_guard.h): refused with a health event, never executed.
  auto refuse = [&](robot::Command::Kind kind, const std::string& why, int raw_action = -1) {
    out_.push_back(
        {robot::Status::State::kRefused, c->id(), kind, 0, why, ctx.NowNs(), raw_action});
    ctx.Report(msg::Severity::Warning, fmt::format("robot command {} refused: {}", c->id(), why));
    Publish(ctx);
    return OkStatus();
  };
  robot::Command::Kind kind;
  if (!robot::FromMessage(c->action(), &kind)) {  // its status names the action sent
    const int action = static_cast<int>(c->action());
    return refuse(robot::Command::Kind::kSay, fmt::format("unknown action {}", action), action);
  }
  robot::Command cmd{kind, c->text() ? c->text()->str() : "",
                     c->goal() ? Eigen::Vector3f(c->goal()->x(), c->goal()->y(), c->goal()->z())
                               : Eigen::Vector3f::Zero()};
  const bool needs_goal = cmd.kind == robot::Command::Kind::kDriveTo ||
                          cmd.kind == robot::Command::Kind::kWalkTo ||
                          cmd.kind == robot::Command::Kind::kShowObject;
  if (needs_goal && c->goal() == nullptr) return refuse(cmd.kind, "no goal");
  if (std::string why; !guard_.Allow(cmd, backend_->Position(), ctx.NowNs(), &why))
    return refuse(cmd.kind, why);
  backend_->Submit(c->id(), cmd, ctx.NowNs(), &out_);
  Reap(ctx, false);
  if (cmd.kind == robot::Command::Kind::kSay &&
      (speech_out_ == "device" || (speech_out_ == "wav" && !speech_dir_.empty()))) {
    std::string wav;
    if (speech_out_ == "wav") {
      std::error_code ec;
      std::filesystem::create_directories(speech_dir_, ec);
      wav = fmt::format("{}/say_{:04d}.wav", speech_dir_, c->id());
    }
    int pid = 0;
    if (Status st = speech::StartSpeaking(cmd.text, wav, 150, &pid); st.ok())
      speaking_.push_back(pid);
    else
      ctx.Report(msg::Severity::Warning, st.message());
  }
  Publish(ctx);
  return OkStatus();
}

void Actuation::Reap(graph::Context& ctx, bool wait) {
  for (size_t i = 0; i < speaking_.size();) {
    Status st;
    if (!speech::Finished(speaking_[i], wait, &st)) {
      ++i;
      continue;
    }
    if (!st.ok()) ctx.Report(msg::Severity::Warning, st.message());
    speaking_.erase(speaking_.begin() + static_cast<long>(i));
  }
}

Status Actuation::Close(graph::Context& ctx) {
  Reap(ctx, true);  // every WAV is complete when the run ends
  return OkStatus();
}

Status Actuation::OnTimer(graph::Context& ctx) {
  scheduled_ = -1;
  Reap(ctx, false);
  backend_->Advance(ctx.NowNs(), &out_);
  Publish(ctx);
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(Actuation);

}  // namespace deixis::ops
