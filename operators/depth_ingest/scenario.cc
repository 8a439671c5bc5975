#include "operators/depth_ingest/scenario.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace deixis::sim {

std::vector<seg::Box> Scenario::Boxes() const {
  std::vector<seg::Box> out;
  for (const auto& o : objects) {
    if (o.kind == "box") out.push_back(seg::BoxOnFloor(o.x, o.z, 0.20f, 0.06f, 0.30f, sensor_height_m));
    else out.push_back(seg::BoxOnFloor(o.x, o.z, 0.08f, 0.08f, 0.25f, sensor_height_m));
  }
  return out;
}

Status ReadScenario(const std::string& path, Scenario* out) {
  try {
    YAML::Node r = YAML::LoadFile(path);
    Scenario s;
    auto line = [&](const YAML::Node& n) { return n.Mark().line + 1; };
    if (r["sensor_height_m"]) s.sensor_height_m = r["sensor_height_m"].as<float>();
    if (r["duration_s"]) s.duration_s = r["duration_s"].as<double>();
    if (r["seed"]) s.seed = r["seed"].as<uint64_t>();
    if (auto p = r["person"]) {
      if (p["height_m"]) s.person.height_m = p["height_m"].as<float>();
      s.person.feet = {p["x"] ? p["x"].as<float>() : 0.0f, -s.sensor_height_m, p["z"] ? p["z"].as<float>() : 2.3f};
    } else {
      s.person.feet = {0, -s.sensor_height_m, 2.3f};
    }
    for (const auto& o : r["objects"]) {
      SceneObject obj{o["kind"].as<std::string>(), o["x"].as<float>(), o["z"].as<float>()};
      if (obj.kind != "bottle" && obj.kind != "box")
        return InvalidArgument(fmt::format("{}:{}: object kind '{}': use bottle or box", path, line(o), obj.kind));
      s.objects.push_back(obj);
    }
    for (const auto& g : r["screenplay"]) {
      Gesture x;
      const std::string what = g["do"].as<std::string>();
      if (what == "wave") x.action = Action::kWave;
      else if (what == "point") x.action = Action::kPoint;
      else if (what == "nod") x.action = Action::kNod;
      else if (what == "shake") x.action = Action::kShake;
      else return InvalidArgument(fmt::format("{}:{}: `do: {}`: use wave, point, nod or shake", path, line(g), what));
      x.start_s = g["at_s"].as<double>();
      if (g["duration_s"]) x.duration_s = g["duration_s"].as<double>();
      if (g["arm"]) x.arm = g["arm"].as<std::string>() == "left" ? Side::kLeft : Side::kRight;
      if (x.action == Action::kPoint) {
        const int k = g["object"].as<int>();
        if (k < 0 || k >= static_cast<int>(s.objects.size()))
          return InvalidArgument(fmt::format("{}:{}: object {} does not exist ({} objects)", path, line(g), k, s.objects.size()));
        x.target = {s.objects[k].x, -s.sensor_height_m, s.objects[k].z};
      }
      s.screenplay.push_back(x);
    }
    *out = std::move(s);
    return OkStatus();
  } catch (const YAML::BadFile&) {
    return NotFound(fmt::format("{}: cannot open the scenario", path));
  } catch (const YAML::Exception& e) {
    return DataLoss(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  }
}

}  // namespace deixis::sim
