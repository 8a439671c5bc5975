#include "operators/simulator/scenario.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

namespace deixis::sim {

std::vector<seg::Box> Scenario::Boxes() const {
  std::vector<seg::Box> out;
  for (const auto& o : objects) {
    if (o.kind == "box")
      out.push_back(seg::BoxOnFloor(o.x, o.z, 0.20f, 0.06f, 0.30f, sensor_height_m));
    else if (o.kind == "bottle")
      out.push_back(seg::BoxOnFloor(o.x, o.z, 0.08f, 0.08f, 0.25f, sensor_height_m));
  }
  return out;
}

std::vector<seg::Cylinder> Scenario::Cylinders() const {
  std::vector<seg::Cylinder> out;
  for (const auto& o : objects)
    if (o.kind == "can")
      out.push_back(seg::CylinderOnFloor(o.x, o.z, 0.033f, 0.12f, sensor_height_m));
  return out;
}

std::vector<Eigen::Vector3f> Scenario::ObjectPositions() const {
  std::vector<Eigen::Vector3f> out;
  for (const auto& o : objects) out.emplace_back(o.x, -sensor_height_m, o.z);
  return out;
}

double Scenario::LastScriptedEnd() const {
  double end = 0;
  for (const auto& g : screenplay) {
    double d = g.duration_s;
    if (d <= 0) {
      switch (g.action) {
        case Action::kWave:
          d = style.wave_s;
          break;
        case Action::kNod:
          d = style.nod_s;
          break;
        case Action::kShake:
          d = style.shake_s;
          break;
        case Action::kPoint:
          d = style.point_hold_s + 2 * style.point_raise_s;
          break;
      }
    }
    end = std::max(end, g.start_s + d * 1.3);
  }
  return end;
}

namespace {
struct BadNumber {
  int line;
  std::string message;
};
}  // namespace

Status ReadScenario(const std::string& path, Scenario* out) {
  try {
    YAML::Node r = YAML::LoadFile(path);
    Scenario s;
    auto line = [&](const YAML::Node& n) { return n.Mark().line + 1; };
    // Every number within what a room, a person and a session can be: NaN, infinities and absurd
    // values are FILE:LINE errors, not a simulated person at 1e30 m.
    auto num = [&](const YAML::Node& n, double lo, double hi, const char* what) {
      const double v = n.as<double>();
      if (!(v >= lo && v <= hi))
        throw BadNumber{line(n), fmt::format("{} {} is not in [{}, {}]", what, n.Scalar(), lo, hi)};
      return v;
    };
    if (r["sensor_height_m"])
      s.sensor_height_m = static_cast<float>(num(r["sensor_height_m"], 0.1, 3, "sensor_height_m"));
    if (r["duration_s"]) s.duration_s = num(r["duration_s"], 0.1, 1e5, "duration_s");
    if (r["seed"]) s.seed = r["seed"].as<uint64_t>();
    if (auto p = r["person"]) {
      if (p["height_m"])
        s.person.height_m = static_cast<float>(num(p["height_m"], 0.5, 2.5, "person height_m"));
      s.person.feet = {p["x"] ? static_cast<float>(num(p["x"], -50, 50, "person x")) : 0.0f,
                       -s.sensor_height_m,
                       p["z"] ? static_cast<float>(num(p["z"], 0.3, 50, "person z")) : 2.3f};
    } else {
      s.person.feet = {0, -s.sensor_height_m, 2.3f};
    }
    for (const auto& o : r["objects"]) {
      SceneObject obj{o["kind"].as<std::string>(),
                      static_cast<float>(num(o["x"], -50, 50, "object x")),
                      static_cast<float>(num(o["z"], 0.3, 50, "object z"))};
      if (obj.kind != "bottle" && obj.kind != "box" && obj.kind != "can")
        return InvalidArgument(fmt::format("{}:{}: object kind '{}': use bottle, box or can", path,
                                           line(o), obj.kind));
      s.objects.push_back(obj);
    }
    if (auto u = r["user"]) {
      if (auto a = u["answers"]) {
        const std::string v = a.as<std::string>();
        if (v == "gesture")
          s.user.answers = AnswerBy::kGesture;
        else if (v == "voice")
          s.user.answers = AnswerBy::kVoice;
        else if (v == "none")
          s.user.answers = AnswerBy::kNone;
        else
          return InvalidArgument(
              fmt::format("{}:{}: `answers: {}`: use gesture, voice or none", path, line(a), v));
      }
      if (u["reaction_s"]) s.user.reaction_s = num(u["reaction_s"], 0, 60, "reaction_s");
      if (auto v = u["voice"]) {
        if (v["pitch"]) s.voice_pitch = static_cast<int>(num(v["pitch"], 0, 99, "voice pitch"));
        if (v["wpm"]) s.voice_wpm = static_cast<int>(num(v["wpm"], 80, 450, "voice wpm"));
      }
      if (auto a = u["aim_deg"]) {
        if (a["elevation"])
          s.person.aim_elevation_deg =
              static_cast<float>(num(a["elevation"], -90, 90, "aim elevation"));
        if (a["azimuth"])
          s.person.aim_azimuth_deg = static_cast<float>(num(a["azimuth"], -90, 90, "aim azimuth"));
        if (a["overshoot_m"])
          s.person.overshoot_m =
              static_cast<float>(num(a["overshoot_m"], -2, 2, "aim overshoot_m"));
      }
      if (auto st = u["style"]) {
        for (const auto& kv : st) {
          const std::string k = kv.first.as<std::string>();
          if (k == "wave_style") {
            const std::string w = kv.second.as<std::string>();
            if (w == "bent_elbow")
              s.style.wave_style = WaveStyle::kBentElbow;
            else if (w == "straight_arm")
              s.style.wave_style = WaveStyle::kStraightArm;
            else if (w == "two_handed")
              s.style.wave_style = WaveStyle::kTwoHanded;
            else
              return InvalidArgument(
                  fmt::format("{}:{}: wave_style '{}': bent_elbow, straight_arm or two_handed",
                              path, line(kv.second), w));
            continue;
          }
          const double v = kv.second.as<double>();
          if (k == "wave_outward_first") {
            if (v != 0 && v != 1)
              return InvalidArgument(fmt::format(
                  "{}:{}: wave_outward_first is 1 (the raised hand swings out first) or 0 (in)",
                  path, line(kv.second)));
            s.style.wave_outward_first = v == 1;
            continue;
          }
          double* f = k == "wave_s"            ? &s.style.wave_s
                      : k == "wave_hz"         ? &s.style.wave_hz
                      : k == "wave_swing_rad"  ? &s.style.wave_swing_rad
                      : k == "wave_centre_rad" ? &s.style.wave_centre_rad
                      : k == "wave_hand_m"     ? &s.style.wave_hand_m
                      : k == "wave_rise"       ? &s.style.wave_rise
                      : k == "nod_s"           ? &s.style.nod_s
                      : k == "nod_hz"          ? &s.style.nod_hz
                      : k == "nod_face_deg"    ? &s.style.nod_face_deg
                      : k == "shake_s"         ? &s.style.shake_s
                      : k == "shake_hz"        ? &s.style.shake_hz
                      : k == "shake_face_deg"  ? &s.style.shake_face_deg
                      : k == "point_hold_s"    ? &s.style.point_hold_s
                                               : nullptr;
          if (k == "point_elbow_rad") {
            s.style.point_elbow_rad = static_cast<float>(v);
          } else if (k == "point_hand_hip_m") {
            s.style.point_hand_hip_m = static_cast<float>(v);
          } else if (f == nullptr) {
            return InvalidArgument(
                fmt::format("{}:{}: unknown style figure '{}'", path, line(kv.first), k));
          } else {
            *f = v;
          }
          // The centre of an arm's swing is an angle from upright, negative over the head.
          if (k == "wave_centre_rad" ? !(std::fabs(v) <= 1.6) : !(v > 0 && v <= 1000))
            return InvalidArgument(
                fmt::format("{}:{}: style figure '{}' must be {}", path, line(kv.first), k,
                            k == "wave_centre_rad" ? "within ±1.6 rad" : "positive"));
        }
      }
    }
    for (const auto& g : r["screenplay"]) {
      Gesture x;
      const std::string what = g["do"].as<std::string>();
      if (what == "wave")
        x.action = Action::kWave;
      else if (what == "point")
        x.action = Action::kPoint;
      else if (what == "nod")
        x.action = Action::kNod;
      else if (what == "shake")
        x.action = Action::kShake;
      else
        return InvalidArgument(
            fmt::format("{}:{}: `do: {}`: use wave, point, nod or shake", path, line(g), what));
      const bool after = static_cast<bool>(g["after_done_s"]);
      if (after == static_cast<bool>(g["at_s"]))
        return InvalidArgument(
            fmt::format("{}:{}: give a step either `at_s` or `after_done_s`", path, line(g)));
      x.start_s =
          after ? num(g["after_done_s"], 0, 1e5, "after_done_s") : num(g["at_s"], 0, 1e5, "at_s");
      if (g["duration_s"]) x.duration_s = num(g["duration_s"], 0.1, 600, "duration_s");
      if (g["arm"]) x.arm = g["arm"].as<std::string>() == "left" ? Side::kLeft : Side::kRight;
      if (x.action == Action::kPoint) {
        const int k = g["object"].as<int>();
        if (k < 0 || k >= static_cast<int>(s.objects.size()))
          return InvalidArgument(fmt::format("{}:{}: object {} does not exist ({} objects)", path,
                                             line(g), k, s.objects.size()));
        x.target = {s.objects[k].x, -s.sensor_height_m, s.objects[k].z};
        s.meant_object = k;
      }
      (after ? s.after_done : s.screenplay).push_back(x);
    }
    *out = std::move(s);
    return OkStatus();
  } catch (const BadNumber& b) {
    return InvalidArgument(fmt::format("{}:{}: {}", path, b.line, b.message));
  } catch (const YAML::BadFile&) {
    return NotFound(fmt::format("{}: cannot open the scenario", path));
  } catch (const YAML::Exception& e) {
    return DataLoss(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
}

}  // namespace deixis::sim
