#include "operators/gestures/gesture_params.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "operators/datasets/hr2i_reader.h"
#include "operators/gestures/features.h"

namespace deixis::gestures {
namespace {

std::vector<dtw::Feature> ReadModel(const YAML::Node& n, int dims, const std::string& what) {
  std::vector<dtw::Feature> out;
  if (!n || !n.IsSequence() || n.size() == 0)
    throw std::runtime_error(what + ": `model` must be a non-empty list of frames");
  for (const auto& row : n) {
    if (!row.IsSequence() || static_cast<int>(row.size()) != dims)
      throw std::runtime_error(
          fmt::format("{}: line {}: a model frame has {} values", what, row.Mark().line + 1, dims));
    dtw::Feature f{0, 0, 0};
    for (int k = 0; k < dims; ++k) f[k] = row[k].as<float>();
    out.push_back(f);
  }
  return out;
}

void WriteModel(YAML::Emitter& e, const std::vector<dtw::Feature>& m, int dims) {
  e << YAML::Key << "model" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : m) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < dims; ++k) e << f[k];
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

ModelSource ReadSource(const YAML::Node& n, const std::string& params_path) {
  ModelSource s;
  s.path = n["path"].as<std::string>();
  if (std::filesystem::path(s.path).is_relative())
    s.path =
        (std::filesystem::path(params_path).parent_path() / s.path).lexically_normal().string();
  if (n["begin"]) s.begin = n["begin"].as<int>();
  if (n["end"]) s.end = n["end"].as<int>();
  return s;
}

void WriteSource(YAML::Emitter& e, const ModelSource& s, const std::string& params_path) {
  std::error_code ec;
  std::filesystem::path dir =
      std::filesystem::absolute(std::filesystem::path(params_path)).parent_path();
  std::filesystem::path rel = std::filesystem::relative(std::filesystem::absolute(s.path), dir, ec);
  e << YAML::Key << "source" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "path" << YAML::Value << (ec || rel.empty() ? s.path : rel.string());
  e << YAML::Key << "begin" << YAML::Value << s.begin << YAML::Key << "end" << YAML::Value << s.end;
  e << YAML::EndMap;
}

// Frames [begin, end] (1-based, 0 = all) of a recording of `n` frames, as 0-based [b, e].
Status Range(const ModelSource& src, size_t n, size_t* b, size_t* e) {
  *b = src.begin > 0 ? static_cast<size_t>(src.begin - 1) : 0;
  *e = src.end > 0 ? static_cast<size_t>(src.end - 1) : n - 1;
  if (*b > *e || *e >= n)
    return InvalidArgument(
        fmt::format("{}: frames {}-{} are outside 1-{}", src.path, src.begin, src.end, n));
  return OkStatus();
}

}  // namespace

Status BuildWaveModel(const ModelSource& src, bool normalize, std::vector<dtw::Feature>* out) {
  ingest::Recording r;
  DEIXIS_RETURN_IF_ERROR(ingest::ReadHr2iRecording(src.path, &r));
  size_t b, e;
  DEIXIS_RETURN_IF_ERROR(Range(src, r.frames.size(), &b, &e));
  features::ArmFeatureOptions opt;
  opt.normalize_wave_distance = normalize;
  out->clear();
  for (size_t i = b; i <= e; ++i) {
    const features::ArmFeatures a =
        features::ComputeArm(r.frames[i].skeleton, features::Side::kRight, opt);
    if (a.valid) out->push_back({a.neck_hand, a.elbow_angle, 0});
  }
  if (out->size() < 2)
    return DataLoss(fmt::format("{}: fewer than 2 usable wave frames", src.path));
  return OkStatus();
}

Status LoadFaceAngles(const ModelSource& src, std::vector<kinect::FaceAngles>* out) {
  ingest::Recording r;
  DEIXIS_RETURN_IF_ERROR(ingest::ReadHr2iRecording(src.path, &r));
  if (!r.has_faces)
    return NotFound(fmt::format("{}: a face model needs the _faces.csv beside it", src.path));
  size_t b, e;
  DEIXIS_RETURN_IF_ERROR(Range(src, r.frames.size(), &b, &e));
  out->clear();
  for (size_t i = b; i <= e; ++i) out->push_back(r.frames[i].face);
  return OkStatus();
}

std::vector<dtw::Feature> FaceModel(const std::vector<kinect::FaceAngles>& faces,
                                    const FaceParams& p) {
  features::FaceFeatureSampler s(p.every_f, p.threshold_deg);
  std::vector<dtw::Feature> out;
  for (const auto& f : faces) {
    auto x = s.Push(f);
    if (x.valid) out.push_back({float(x.pitch), float(x.roll), float(x.yaw)});
  }
  return out;
}

Status ReadGestureParams(const std::string& path, GestureParams* out) {
  try {
    YAML::Node root = YAML::LoadFile(path);
    GestureParams p;
    auto w = root["wave"];
    p.wave.mu = w["mu"].as<float>();
    p.wave.alpha = w["alpha"].as<float>();
    if (w["normalize"]) p.wave.normalize = w["normalize"].as<bool>();
    if (w["method"]) p.wave.method = w["method"].as<std::string>();
    if (p.wave.method != "dtw" && p.wave.method != "swings" && p.wave.method != "both")
      return InvalidArgument(
          fmt::format("{}: wave method '{}': use dtw, swings or both", path, p.wave.method));
    if (auto sw = w["swings"]) {
      if (sw["amplitude_cm"])
        return InvalidArgument(fmt::format(
            "{}: wave.swings has `amplitude_cm`, the parameters of the first hand-swing "
            "recogniser; the wave recogniser changed (wave_swings.h): retrain with "
            "deixis train",
            path));
      WaveSwingParams& ws = p.wave.swings;
      ws.amplitude_m = sw["amplitude_m"].as<float>();
      ws.min_swings = sw["min_swings"].as<int>();
      ws.max_swing_frames = sw["max_swing_frames"].as<int>();
      ws.min_height_m = sw["min_height_m"].as<float>();
      ws.dominance = sw["dominance"].as<float>();
      ws.arc_min_height_m = sw["arc_min_height_m"].as<float>();
      ws.forward_dominance = sw["forward_dominance"].as<float>();
      // Added later: a profile written before them has arcs without a dominance test and no sweeps.
      if (sw["arc_dominance"]) ws.arc_dominance = sw["arc_dominance"].as<float>();
      if (sw["sweep_min_height_m"]) ws.sweep_min_height_m = sw["sweep_min_height_m"].as<float>();
      if (sw["sweep_dominance"]) ws.sweep_dominance = sw["sweep_dominance"].as<float>();
      if (sw["odd_swings"]) ws.odd_swings = sw["odd_swings"].as<int>();
      if (sw["retrace"]) ws.retrace = sw["retrace"].as<float>();
      if (sw["continue_factor"]) ws.continue_factor = sw["continue_factor"].as<float>();
      if (sw["lowered_ends"]) ws.lowered_ends = sw["lowered_ends"].as<int>();
      if (sw["motion_bounds"]) ws.motion_bounds = sw["motion_bounds"].as<int>();
      if (sw["mirror_min_height_m"]) ws.mirror_min_height_m = sw["mirror_min_height_m"].as<float>();
      if (sw["other_hand_max"]) ws.other_hand_max = sw["other_hand_max"].as<float>();
      if (!(ws.amplitude_m > 0) || ws.min_swings < 1 || ws.max_swing_frames < 2 ||
          !std::isfinite(ws.min_height_m) || !(ws.dominance >= 0) || !(ws.forward_dominance >= 0) ||
          !std::isfinite(ws.arc_min_height_m) || !(ws.arc_dominance >= 0) ||
          !(ws.sweep_dominance >= 0) || !std::isfinite(ws.arc_dominance) ||
          !std::isfinite(ws.sweep_dominance) || !std::isfinite(ws.sweep_min_height_m) ||
          ws.odd_swings < 0 || ws.odd_swings > 10 || !(ws.retrace >= 0) ||
          !std::isfinite(ws.retrace) || !(ws.continue_factor >= 1 && ws.continue_factor <= 4) ||
          (ws.lowered_ends != 0 && ws.lowered_ends != 1) ||
          (ws.motion_bounds != 0 && ws.motion_bounds != 1) ||
          !std::isfinite(ws.mirror_min_height_m) || !(ws.other_hand_max >= 0) ||
          !std::isfinite(ws.other_hand_max))
        return InvalidArgument(
            fmt::format("{}: wave.swings: amplitude_m > 0, min_swings >= 1, max_swing_frames >= 2, "
                        "dominance, forward_dominance, arc_dominance and sweep_dominance >= 0, "
                        "heights finite, odd_swings 0-10, retrace >= 0, continue_factor 1-4, "
                        "lowered_ends and motion_bounds 0 or 1, other_hand_max >= 0",
                        path));
    }
    if (w["source"]) {
      p.wave.source = ReadSource(w["source"], path);
    } else {
      p.wave.model = ReadModel(w["model"], 2, path + ": wave");
    }
    auto f = root["face"];
    if (f["method"]) p.face.method = f["method"].as<std::string>();
    if (p.face.method != "paper" && p.face.method != "swings")
      return InvalidArgument(
          fmt::format("{}: face method '{}': use paper or swings", path, p.face.method));
    p.face.every_f = f["every_f"].as<int>();
    p.face.threshold_deg = f["threshold_deg"].as<float>();
    for (auto [name, head] : {std::pair{"nod", &p.nod}, std::pair{"negate", &p.negate}}) {
      head->mu = root[name]["mu"].as<float>();
      if (root[name]["source"]) {
        head->source = ReadSource(root[name]["source"], path);
      } else {
        head->model = ReadModel(root[name]["model"], 3, path + ": " + name);
      }
      if (auto sw = root[name]["swings"]) {
        head->swings.amplitude_deg = sw["amplitude_deg"].as<float>();
        head->swings.min_swings = sw["min_swings"].as<int>();
        head->swings.max_swing_frames = sw["max_swing_frames"].as<int>();
        head->swings.dominance = sw["dominance"].as<float>();
        if (sw["median"]) head->swings.median = sw["median"].as<int>();
        if (head->swings.median != 1 && head->swings.median != 3)
          return InvalidArgument(fmt::format("{}: {}.swings.median {}: 1 (off) or 3", path, name,
                                             head->swings.median));
      }
      if (root[name]["signal"]) {
        if (head == &p.negate)
          return InvalidArgument(
              fmt::format("{}: negate.signal: a shake is always the face yaw; remove it", path));
        head->signal = root[name]["signal"].as<std::string>();
        if (head->signal != "head" && head->signal != "face" && head->signal != "either")
          return InvalidArgument(
              fmt::format("{}: nod.signal '{}': use head, face or either", path, head->signal));
      }
    }
    auto pt = root["point"];
    p.point.min_hand_hip_m = pt["min_hand_hip_m"].as<float>();
    p.point.min_elbow_rad = pt["min_elbow_rad"].as<float>();
    p.point.frames = pt["frames"].as<int>();
    p.point.max_hand_step_m = pt["max_hand_step_m"].as<float>();
    if (pt["max_rise_deg"]) p.point.max_rise_deg = pt["max_rise_deg"].as<float>();
    if (pt["min_elevation_deg"]) p.point.min_elevation_deg = pt["min_elevation_deg"].as<float>();
    if (pt["hold_radius_m"]) p.point.hold_radius_m = pt["hold_radius_m"].as<float>();
    if (pt["gap_frames"]) p.point.gap_frames = pt["gap_frames"].as<int>();
    if (pt["one_arm"]) p.point.one_arm = pt["one_arm"].as<bool>();
    if (pt["from_rest_frames"]) p.point.from_rest_frames = pt["from_rest_frames"].as<int>();
    if (pt["other_rest_m"]) p.point.other_rest_m = pt["other_rest_m"].as<float>();
    if (pt["rest_m"]) p.point.rest_m = pt["rest_m"].as<float>();
    if (pt["still_m"]) p.point.still_m = pt["still_m"].as<float>();
    if (pt["still_frames"]) p.point.still_frames = pt["still_frames"].as<int>();
    if (!(p.point.min_elevation_deg >= 0 && p.point.min_elevation_deg <= 180) ||
        !(p.point.hold_radius_m >= 0 && p.point.hold_radius_m <= 1) || p.point.gap_frames < 0 ||
        p.point.gap_frames > 300 || !std::isfinite(p.point.max_rise_deg) ||
        p.point.from_rest_frames < 0 || p.point.from_rest_frames > 3000 ||
        !(p.point.other_rest_m >= 0 && p.point.other_rest_m <= 2) ||
        !(p.point.rest_m >= 0 && p.point.rest_m <= 2) ||
        !(p.point.still_m >= 0 && p.point.still_m <= 2) || p.point.still_frames < 1 ||
        p.point.still_frames > 3000)
      return InvalidArgument(fmt::format(
          "{}: point: min_elevation_deg in [0, 180], hold_radius_m in [0, 1] (m), gap_frames in "
          "[0, 300], max_rise_deg finite, from_rest_frames in [0, 3000], other_rest_m, rest_m and "
          "still_m in [0, 2] (m), still_frames in [1, 3000]",
          path));
    if (root["max_gap_frames"]) p.max_gap_frames = root["max_gap_frames"].as<int>();
    if (root["merge_gap_frames"]) p.merge_gap_frames = root["merge_gap_frames"].as<int>();
    if (root["provenance"]) p.provenance = root["provenance"].as<std::string>();
    if (p.face.every_f < 1 || p.point.frames < 1 || !(p.wave.alpha >= 0 && p.wave.alpha <= 1))
      return InvalidArgument(
          fmt::format("{}: every_f and frames must be >= 1, alpha in [0, 1]", path));
    // Thresholds are numbers a detector can compare with: NaN passes no comparison and, in a
    // threshold, silently turns a test off (or on).
    auto finite = [](std::initializer_list<float> v) {
      for (float x : v)
        if (!std::isfinite(x)) return false;
      return true;
    };
    if (!finite({p.wave.mu, p.face.threshold_deg, p.nod.mu, p.negate.mu, p.point.min_hand_hip_m,
                 p.point.min_elbow_rad, p.point.max_hand_step_m}) ||
        !(p.wave.mu >= 0) || !(p.point.max_hand_step_m > 0))
      return InvalidArgument(fmt::format(
          "{}: mu, threshold_deg, min_hand_hip_m, min_elbow_rad and max_hand_step_m must "
          "be finite (mu >= 0, max_hand_step_m > 0)",
          path));
    for (const HeadParams* head : {&p.nod, &p.negate}) {
      const SwingParams& sw = head->swings;
      if (!(sw.amplitude_deg > 0 && sw.amplitude_deg < 360) || sw.min_swings < 1 ||
          sw.max_swing_frames < 2 || !(sw.dominance > 0 && std::isfinite(sw.dominance)))
        return InvalidArgument(
            fmt::format("{}: {}.swings: amplitude_deg in (0, 360), min_swings >= 1, "
                        "max_swing_frames >= 2, dominance > 0 and finite",
                        path, head == &p.nod ? "nod" : "negate"));
    }
    if (!p.wave.source.empty())
      DEIXIS_RETURN_IF_ERROR(BuildWaveModel(p.wave.source, p.wave.normalize, &p.wave.model));
    for (HeadParams* head : {&p.nod, &p.negate}) {
      if (head->source.empty()) continue;
      std::vector<kinect::FaceAngles> faces;
      DEIXIS_RETURN_IF_ERROR(LoadFaceAngles(head->source, &faces));
      head->model = FaceModel(faces, p.face);
    }
    *out = std::move(p);
    return OkStatus();
  } catch (const YAML::BadFile&) {
    return NotFound(fmt::format("{}: cannot open the gesture parameters", path));
  } catch (const YAML::Exception& e) {
    return DataLoss(fmt::format("{}:{}: {}", path, e.mark.line + 1, e.msg));
  } catch (const std::exception& e) {
    return DataLoss(e.what());
  }
}

Status WriteGestureParams(const std::string& path, const GestureParams& p) {
  YAML::Emitter e;
  e << YAML::Comment("deixis gesture parameters and reference models, written by `deixis train`");
  e << YAML::BeginMap;
  e << YAML::Key << "provenance" << YAML::Value << p.provenance;
  e << YAML::Key << "max_gap_frames" << YAML::Value << p.max_gap_frames;
  e << YAML::Key << "merge_gap_frames" << YAML::Value << p.merge_gap_frames;
  e << YAML::Key << "wave" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mu" << YAML::Value << p.wave.mu;
  e << YAML::Key << "alpha" << YAML::Value << p.wave.alpha;
  e << YAML::Key << "normalize" << YAML::Value << p.wave.normalize;
  e << YAML::Key << "method" << YAML::Value << p.wave.method;
  e << YAML::Key << "swings" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "amplitude_m" << YAML::Value << p.wave.swings.amplitude_m;
  e << YAML::Key << "min_swings" << YAML::Value << p.wave.swings.min_swings;
  e << YAML::Key << "max_swing_frames" << YAML::Value << p.wave.swings.max_swing_frames;
  e << YAML::Key << "min_height_m" << YAML::Value << p.wave.swings.min_height_m;
  e << YAML::Key << "dominance" << YAML::Value << p.wave.swings.dominance;
  e << YAML::Key << "arc_min_height_m" << YAML::Value << p.wave.swings.arc_min_height_m;
  e << YAML::Key << "forward_dominance" << YAML::Value << p.wave.swings.forward_dominance;
  e << YAML::Key << "arc_dominance" << YAML::Value << p.wave.swings.arc_dominance;
  e << YAML::Key << "sweep_min_height_m" << YAML::Value << p.wave.swings.sweep_min_height_m;
  e << YAML::Key << "sweep_dominance" << YAML::Value << p.wave.swings.sweep_dominance;
  e << YAML::Key << "odd_swings" << YAML::Value << p.wave.swings.odd_swings;
  e << YAML::Key << "retrace" << YAML::Value << p.wave.swings.retrace;
  e << YAML::Key << "continue_factor" << YAML::Value << p.wave.swings.continue_factor;
  e << YAML::Key << "lowered_ends" << YAML::Value << p.wave.swings.lowered_ends;
  e << YAML::Key << "motion_bounds" << YAML::Value << p.wave.swings.motion_bounds;
  e << YAML::Key << "mirror_min_height_m" << YAML::Value << p.wave.swings.mirror_min_height_m;
  e << YAML::Key << "other_hand_max" << YAML::Value << p.wave.swings.other_hand_max << YAML::EndMap;
  if (!p.wave.source.empty())
    WriteSource(e, p.wave.source, path);
  else
    WriteModel(e, p.wave.model, 2);
  e << YAML::EndMap;
  e << YAML::Key << "face" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "method" << YAML::Value << p.face.method;
  e << YAML::Key << "every_f" << YAML::Value << p.face.every_f;
  e << YAML::Key << "threshold_deg" << YAML::Value << p.face.threshold_deg << YAML::EndMap;
  for (auto [name, head] : {std::pair{"nod", &p.nod}, std::pair{"negate", &p.negate}}) {
    e << YAML::Key << name << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "mu" << YAML::Value << head->mu;
    e << YAML::Key << "swings" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "amplitude_deg" << YAML::Value << head->swings.amplitude_deg;
    e << YAML::Key << "min_swings" << YAML::Value << head->swings.min_swings;
    e << YAML::Key << "max_swing_frames" << YAML::Value << head->swings.max_swing_frames;
    e << YAML::Key << "dominance" << YAML::Value << head->swings.dominance;
    e << YAML::Key << "median" << YAML::Value << head->swings.median << YAML::EndMap;
    if (head == &p.nod) e << YAML::Key << "signal" << YAML::Value << head->signal;
    if (!head->source.empty())
      WriteSource(e, head->source, path);
    else
      WriteModel(e, head->model, 3);
    e << YAML::EndMap;
  }
  e << YAML::Key << "point" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "min_hand_hip_m" << YAML::Value << p.point.min_hand_hip_m;
  e << YAML::Key << "min_elbow_rad" << YAML::Value << p.point.min_elbow_rad;
  e << YAML::Key << "frames" << YAML::Value << p.point.frames;
  e << YAML::Key << "max_rise_deg" << YAML::Value << p.point.max_rise_deg;
  e << YAML::Key << "min_elevation_deg" << YAML::Value << p.point.min_elevation_deg;
  e << YAML::Key << "hold_radius_m" << YAML::Value << p.point.hold_radius_m;
  e << YAML::Key << "gap_frames" << YAML::Value << p.point.gap_frames;
  e << YAML::Key << "one_arm" << YAML::Value << p.point.one_arm;
  e << YAML::Key << "from_rest_frames" << YAML::Value << p.point.from_rest_frames;
  e << YAML::Key << "other_rest_m" << YAML::Value << p.point.other_rest_m;
  e << YAML::Key << "rest_m" << YAML::Value << p.point.rest_m;
  e << YAML::Key << "still_m" << YAML::Value << p.point.still_m;
  e << YAML::Key << "still_frames" << YAML::Value << p.point.still_frames;
  e << YAML::Key << "max_hand_step_m" << YAML::Value << p.point.max_hand_step_m << YAML::EndMap;
  e << YAML::EndMap;
  std::ofstream f(path);
  if (!f) return NotFound(fmt::format("{}: cannot write", path));
  f << e.c_str() << "\n";
  return f ? OkStatus() : DataLoss(fmt::format("{}: write failed", path));
}

}  // namespace deixis::gestures
