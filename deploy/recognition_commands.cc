#include "deploy/recognition_commands.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "deploy/cli_support.h"
#include "deploy/evaluation/gesture_stats.h"
#include "deploy/evaluation/recognition_eval.h"
#include "operators/gestures/features.h"

namespace deixis::cli {
namespace {

namespace fs = std::filesystem;
using eval::kGestures;

const char* kNames[kGestures] = {"wave", "nod", "negate", "point_at"};
const char* kColors[kGestures] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd"};

nlohmann::json Num(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

bool LoadData(const std::vector<std::string>& dirs, bool normalize_wave,
              std::vector<eval::PreparedSequence>* seqs, std::vector<std::string>* warnings) {
  for (const auto& d : dirs) {
    ingest::Dataset ds;
    Status st = ingest::LoadDataset(d, &ds);
    if (!st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return false;
    }
    for (const auto& w : ds.warnings) {
      std::fprintf(stderr, "warning: %s\n", w.c_str());
      warnings->push_back(w);
    }
    for (const auto& s : ds.sequences) seqs->push_back(eval::Prepare(s, normalize_wave));
  }
  if (seqs->empty()) {
    std::fprintf(stderr, "deixis: no sequences in %s\n",
                 fmt::format("{}", fmt::join(dirs, ", ")).c_str());
    return false;
  }
  return true;
}

nlohmann::json Head(const gestures::FaceParams& f, const gestures::HeadParams& h,
                    bool nod = false) {
  if (f.method == "swings") {
    nlohmann::json j = {{"amplitude_deg", h.swings.amplitude_deg},
                        {"min_swings", h.swings.min_swings},
                        {"max_swing_frames", h.swings.max_swing_frames},
                        {"dominance", h.swings.dominance},
                        {"median", h.swings.median}};
    if (nod) j["signal"] = h.signal;
    return j;
  }
  return {{"mu", h.mu}};
}

nlohmann::json ParamsJson(const gestures::GestureParams& p) {
  nlohmann::json wave{{"method", p.wave.method}};
  if (p.wave.method != "swings") {
    wave["mu"] = p.wave.mu;
    wave["alpha"] = p.wave.alpha;
    wave["normalize"] = p.wave.normalize;
  }
  if (p.wave.method != "dtw")
    wave["swings"] = {{"amplitude_m", p.wave.swings.amplitude_m},
                      {"min_swings", p.wave.swings.min_swings},
                      {"max_swing_frames", p.wave.swings.max_swing_frames},
                      {"min_height_m", p.wave.swings.min_height_m},
                      {"dominance", p.wave.swings.dominance},
                      {"arc_min_height_m", p.wave.swings.arc_min_height_m},
                      {"forward_dominance", p.wave.swings.forward_dominance},
                      {"arc_dominance", p.wave.swings.arc_dominance},
                      {"sweep_min_height_m", p.wave.swings.sweep_min_height_m},
                      {"sweep_dominance", p.wave.swings.sweep_dominance},
                      {"odd_swings", p.wave.swings.odd_swings},
                      {"retrace", p.wave.swings.retrace},
                      {"continue_factor", p.wave.swings.continue_factor},
                      {"lowered_ends", p.wave.swings.lowered_ends},
                      {"motion_bounds", p.wave.swings.motion_bounds},
                      {"mirror_min_height_m", p.wave.swings.mirror_min_height_m},
                      {"other_hand_max", p.wave.swings.other_hand_max}};
  return {{"wave", wave},
          {"face",
           {{"method", p.face.method},
            {"every_f", p.face.every_f},
            {"threshold_deg", p.face.threshold_deg}}},
          {"nod", Head(p.face, p.nod, /*nod=*/true)},
          {"negate", Head(p.face, p.negate)},
          {"point",
           {{"min_hand_hip_m", p.point.min_hand_hip_m},
            {"min_elbow_rad", p.point.min_elbow_rad},
            {"frames", p.point.frames},
            {"min_elevation_deg", p.point.min_elevation_deg},
            {"hold_radius_m", p.point.hold_radius_m},
            {"gap_frames", p.point.gap_frames},
            {"one_arm", p.point.one_arm},
            {"from_rest_frames", p.point.from_rest_frames},
            {"other_rest_m", p.point.other_rest_m},
            {"still_m", p.point.still_m},
            {"still_frames", p.point.still_frames},
            {"rest_m", p.point.rest_m}}}};
}

nlohmann::json ReportJson(const eval::EvalReport& r) {
  nlohmann::json j = nlohmann::json::object();
  for (int g = 0; g < kGestures; ++g) {
    const eval::GestureScores& s = r.gestures[g];
    const auto f1 = eval::MeanStd(s.f1_at_04), jc = eval::MeanStd(s.jaccard_at_7);
    nlohmann::json gj{{"f1_at_0.4", {{"mean", Num(f1.mean)}, {"std", Num(f1.std)}}},
                      {"jaccard_at_7", {{"mean", Num(jc.mean)}, {"std", Num(jc.std)}}}};
    gj["subjects"] = nlohmann::json::object();
    for (size_t k = 0; k < s.subjects.size(); ++k)
      gj["subjects"][s.subjects[k]] = {{"f1_at_0.4", Num(s.f1_at_04[k])},
                                       {"jaccard_at_7", Num(s.jaccard_at_7[k])}};
    gj["sequences"] = nlohmann::json::object();
    for (size_t k = 0; k < s.sequences.size(); ++k)
      gj["sequences"][s.sequences[k]] = {{"f1_at_0.4", Num(s.seq_f1_at_04[k])},
                                         {"jaccard_at_7", Num(s.seq_jaccard_at_7[k])}};
    auto curve = [&](const std::vector<double>& xs,
                     const std::vector<std::vector<double>>& per_subject, const char* xname) {
      nlohmann::json c{{xname, xs}};
      std::vector<nlohmann::json> mean, sd;
      for (size_t i = 0; i < xs.size(); ++i) {
        std::vector<double> col;
        for (const auto& row : per_subject) col.push_back(row[i]);
        auto m = eval::MeanStd(col);
        mean.push_back(Num(m.mean));
        sd.push_back(Num(m.std));
      }
      c["mean"] = mean;
      c["std"] = sd;
      return c;
    };
    gj["f1_curve"] = curve(s.overlaps, s.f1_curve, "overlap");
    gj["jaccard_curve"] = curve(s.dncs, s.jaccard_curve, "do_not_care");
    j[kNames[g]] = gj;
  }
  return j;
}

void PrintReport(const eval::EvalReport& r, const char* title) {
  std::printf(
      "%s\n  F1 at overlap 0.4 (Jaccard at 7 dnc), mean ± std over subjects; false alarms (wave, "
      "nod, negate) and false points per minute of other activity\n  %-10s %4s",
      title, "dataset", "subj");
  for (int g = 0; g < kGestures; ++g) std::printf("  %-20s", kNames[g]);
  std::printf("  %s\n", "false alarms");
  for (const eval::DatasetSummary& d : eval::ByDataset(r)) {
    std::printf("  %-10s %4d", d.dataset.c_str(), d.subjects);
    for (int g = 0; g < kGestures; ++g) {
      if (std::isnan(d.f1[g].mean))
        std::printf("  %-20s", "-");
      else
        std::printf("  %-20s", fmt::format("{:.2f} ± {:.2f} ({:.2f})", d.f1[g].mean, d.f1[g].std,
                                           d.jaccard[g].mean)
                                   .c_str());
    }
    if (d.other_minutes > 0)
      std::printf("  %.2f/min (%d wave, %d nod, %d negate in %.1f min); points %.2f/min (%d)\n",
                  d.FalseAlarmsPerMinute(), d.false_alarms[0], d.false_alarms[1], d.false_alarms[2],
                  d.other_minutes, d.FalsePointsPerMinute(), d.false_alarms[3]);
    else
      std::printf("  -\n");
  }
  std::printf("  announced after the labelled start, median s (gestures found in streams)\n");
  for (const eval::DatasetSummary& d : eval::ByDataset(r)) {
    std::printf("  %-10s     ", d.dataset.c_str());
    for (int g = 0; g < kGestures; ++g)
      std::printf(
          "  %-20s",
          d.announced_n[g]
              ? fmt::format("{:.2f} s ({})", d.announced_median_s[g], d.announced_n[g]).c_str()
              : "-");
    std::printf("\n");
  }
}

nlohmann::json DatasetsJson(const eval::EvalReport& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const eval::DatasetSummary& d : eval::ByDataset(r)) {
    nlohmann::json dj{{"subjects", d.subjects}};
    for (int g = 0; g < kGestures; ++g)
      dj["gestures"][kNames[g]] = {
          {"f1_at_0.4", {{"mean", Num(d.f1[g].mean)}, {"std", Num(d.f1[g].std)}}},
          {"jaccard_at_7", {{"mean", Num(d.jaccard[g].mean)}, {"std", Num(d.jaccard[g].std)}}},
          {"announced_s", {{"median", Num(d.announced_median_s[g])}, {"n", d.announced_n[g]}}}};
    dj["false_alarms"] = {{"minutes", d.other_minutes},
                          {"wave", d.false_alarms[0]},
                          {"nod", d.false_alarms[1]},
                          {"negate", d.false_alarms[2]},
                          {"per_minute", Num(d.FalseAlarmsPerMinute())},
                          {"point_at", d.false_alarms[3]},
                          {"point_at_per_minute", Num(d.FalsePointsPerMinute())}};
    j[d.dataset] = dj;
  }
  return j;
}

// The sequences with false alarms in them, each with its minutes of other activity: where a
// recogniser fires on something else (for train, the LOSOCV folds' detections).
nlohmann::json FalseAlarmSequencesJson(const eval::EvalReport& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const eval::FalseAlarmRow& row : r.false_alarms)
    if (row.count[0] + row.count[1] + row.count[2] + row.count[3] > 0)
      j.push_back({{"dataset", row.dataset},
                   {"subject", row.subject},
                   {"sequence", row.sequence},
                   {"minutes", row.minutes},
                   {"wave", row.count[0]},
                   {"nod", row.count[1]},
                   {"negate", row.count[2]},
                   {"point_at", row.count[3]}});
  return j;
}

// One Fig. 8 panel: a line per gesture, mean over subjects with ±std bars.
std::string Svg(const eval::EvalReport& r, bool f1, const std::string& title) {
  const double W = 560, H = 380, L = 60, R = 130, T = 40, B = 50;
  const auto& xs0 = f1 ? r.gestures[0].overlaps : r.gestures[0].dncs;
  const double xmin = xs0.front(), xmax = xs0.back();
  auto X = [&](double x) { return L + (x - xmin) / (xmax - xmin) * (W - L - R); };
  auto Y = [&](double y) { return H - B - y * (H - T - B); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"22\" font-size=\"14\">{}</text>\n",
      W, H, L, title);
  for (int k = 0; k <= 10; ++k) {
    const double y = k / 10.0;
    s += fmt::format(
        "<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.1f}</text>\n",
        L, W - R, Y(y), Y(y), L - 6, Y(y) + 4, y);
  }
  for (double x : xs0)
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", X(x),
                     H - B + 18, f1 ? fmt::format("{:.1f}", x) : fmt::format("{:.0f}", x));
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", (L + W - R) / 2,
                   H - 12, f1 ? "overlap threshold for a true positive" : "\"do not care\" frames");
  s += fmt::format(
      "<text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">{}</text>\n",
      (T + H - B) / 2, (T + H - B) / 2, f1 ? "F1" : "Jaccard index");
  s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", L, W - R,
                   Y(0), Y(0));
  s += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"black\"/>\n", L, L, Y(0),
                   Y(1));
  for (int g = 0; g < kGestures; ++g) {
    const auto& gs = r.gestures[g];
    const auto& xs0g = f1 ? gs.overlaps : gs.dncs;
    // Shift each gesture's points a little sideways so that the ±std bars do not hide each other.
    std::vector<double> xs;
    const double dx = (xmax - xmin) / 200.0 * (g - 1.5);
    for (double x : xs0g) xs.push_back(x + dx);
    const auto& rows = f1 ? gs.f1_curve : gs.jaccard_curve;
    std::string pts;
    for (size_t i = 0; i < xs.size(); ++i) {
      std::vector<double> col;
      for (const auto& row : rows) col.push_back(row[i]);
      const auto m = eval::MeanStd(col);
      if (std::isnan(m.mean)) continue;
      pts += fmt::format("{:.1f},{:.1f} ", X(xs[i]), Y(m.mean));
      s += fmt::format(
          "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" "
          "stroke-opacity=\"0.5\"/>\n",
          X(xs[i]), Y(std::min(1.0, m.mean + m.std)), Y(std::max(0.0, m.mean - m.std)), kColors[g]);
    }
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                     pts, kColors[g]);
    s += fmt::format(
        "<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"/>"
        "<text x=\"{}\" y=\"{}\">{}</text>\n",
        W - R + 12, W - R + 32, T + 20 + 20 * g, T + 20 + 20 * g, kColors[g], W - R + 38,
        T + 24 + 20 * g, kNames[g]);
  }
  return s + "</svg>\n";
}

bool WritePlots(const std::string& dir, const eval::EvalReport& r, const std::string& what) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (bool f1 : {true, false}) {
    const std::string path = dir + (f1 ? "/f1_vs_overlap.svg" : "/jaccard_vs_dnc.svg");
    std::ofstream f(path);
    f << Svg(
        r, f1,
        fmt::format("{}: {}",
                    f1 ? "F1 by overlap threshold" : "Jaccard index by do-not-care frames", what));
    if (!f) {
      std::fprintf(stderr, "deixis: cannot write %s\n", path.c_str());
      return false;
    }
    std::printf("plot: %s\n", path.c_str());
  }
  return true;
}

}  // namespace

int Train(const TrainArgs& a) {
  std::vector<eval::PreparedSequence> seqs;
  std::vector<std::string> warnings;
  if (!LoadData(a.data, a.normalize_wave, &seqs, &warnings)) return 1;
  const std::string models_dir =
      a.models.empty() ? (fs::path(a.data.front()).parent_path() / "hr2i_extras").string()
                       : a.models;
  eval::ModelSources models;
  if (Status st = eval::LoadModelSources(models_dir, &models, a.normalize_wave); !st.ok()) {
    std::fprintf(stderr, "deixis: reference models: %s (give --models DIR)\n",
                 st.message().c_str());
    return 1;
  }
  eval::TrainOptions opt;
  for (const auto& g : a.grid)
    if (Status st = eval::OverrideGrid(g, &opt.grid); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 2;
    }
  opt.cross_validate = !a.no_cv;
  opt.face_method = a.face_method;
  opt.normalize_wave = a.normalize_wave;
  opt.wave_method = a.wave_method;
  opt.select = a.select;
  opt.tie = a.tie;
  opt.progress = [](const std::string& s) {
    std::printf("  %s\n", s.c_str());
    std::fflush(stdout);
  };
  std::printf("train: %zu sequences, %zu configurations, models from %s\n", seqs.size(),
              eval::GridSize(opt.grid), models_dir.c_str());
  eval::TrainResult res;
  if (Status st = eval::Train(seqs, models, opt, &res); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  std::printf(
      "grid search done in %.2f s (%zu configurations; leave-one-subject-out over %zu folds)\n",
      res.seconds, res.configurations, res.folds.size());
  for (const auto& f : res.folds)
    std::printf("  without subject %s: %s\n", f.left_out.c_str(),
                ParamsJson(f.params).dump().c_str());
  if (!res.folds.empty())
    PrintReport(res.losocv,
                "leave-one-subject-out (each subject scored with parameters trained without it):");
  res.params.provenance = fmt::format("deixis train --data {} ({} sequences), models from {}",
                                      fmt::join(a.data, " "), seqs.size(), models_dir);
  if (Status st = gestures::WriteGestureParams(a.out, res.params); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("parameters (trained on all %zu sequences): %s\nwritten to %s\n", seqs.size(),
              ParamsJson(res.params).dump().c_str(), a.out.c_str());
  if (!a.plots.empty() && !res.folds.empty() && !WritePlots(a.plots, res.losocv, "LOSOCV"))
    return 1;
  if (!a.json.empty()) {
    nlohmann::json j{{"command", "train"},
                     {"data", a.data},
                     {"models", models_dir},
                     {"params", a.out},
                     {"seconds", res.seconds},
                     {"configurations", res.configurations},
                     {"chosen", ParamsJson(res.params)},
                     {"select", a.select},
                     {"tie", a.tie},
                     {"warnings", warnings}};
    j["folds"] = nlohmann::json::array();
    for (const auto& f : res.folds)
      j["folds"].push_back({{"left_out", f.left_out}, {"params", ParamsJson(f.params)}});
    if (!res.folds.empty()) {
      j["gestures"] = ReportJson(res.losocv);
      j["datasets"] = DatasetsJson(res.losocv);
      j["false_alarm_sequences"] = FalseAlarmSequencesJson(res.losocv);
    }
    if (!WriteJson(a.json, j)) return 1;
  }
  return 0;
}

int Eval(const EvalArgs& a) {
  gestures::GestureParams p;
  if (Status st = gestures::ReadGestureParams(a.params, &p); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  std::vector<eval::PreparedSequence> seqs;
  std::vector<std::string> warnings;
  if (!LoadData(a.data, p.wave.normalize, &seqs, &warnings)) return 1;
  eval::EvalReport r =
      eval::Score(seqs, [&](const std::string&) -> const gestures::GestureParams& { return p; });
  // The detections themselves, per sequence and gesture, beside the labels (derived figures only).
  nlohmann::json events = nlohmann::json::object();
  for (const auto& s : seqs) {
    const auto det = eval::Detect(s, p);
    nlohmann::json sj = nlohmann::json::object();
    for (int g = 0; g < kGestures; ++g) {
      nlohmann::json d = nlohmann::json::array(), t = nlohmann::json::array();
      for (const auto& x : det[g]) d.push_back({x.begin, x.end});
      for (const auto& x : s.truth[g]) t.push_back({x.begin, x.end});
      sj[kNames[g]] = {{"detected", d}, {"labelled", t}};
    }
    events[s.name] = sj;
  }
  PrintReport(r, fmt::format("eval of {} on {} sequences:", a.params, seqs.size()).c_str());
  if (!a.plots.empty() && !WritePlots(a.plots, r, "eval")) return 1;
  if (!a.json.empty()) {
    nlohmann::json j{{"command", "eval"},
                     {"data", a.data},
                     {"params", a.params},
                     {"gestures", ReportJson(r)},
                     {"datasets", DatasetsJson(r)},
                     {"events", events},
                     {"false_alarm_sequences", FalseAlarmSequencesJson(r)},
                     {"warnings", warnings}};
    if (!WriteJson(a.json, j)) return 1;
  }
  return 0;
}

int GestureStats(const StatsArgs& a) {
  std::vector<ingest::Sequence> seqs;
  for (const auto& d : a.data) {
    ingest::Dataset ds;
    if (Status st = ingest::LoadDataset(d, &ds); !st.ok()) {
      std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
      return 1;
    }
    for (auto& s : ds.sequences) seqs.push_back(std::move(s));
  }
  const eval::GestureStats st = eval::MeasureGestures(seqs);
  nlohmann::json j{{"command", "gesture-stats"}, {"data", a.data}};
  std::printf("how the gestures are performed (%zu sequences): mean ± std across subjects\n",
              seqs.size());
  for (const auto& [g, figures] : st.by_gesture) {
    std::printf("  %s\n", g.c_str());
    for (const auto& [name, sp] : figures) {
      std::printf("    %-30s %8.3f ± %-8.3f (%d subjects, %d instances, %.3f to %.3f)\n",
                  name.c_str(), sp.mean, sp.std, sp.subjects, sp.instances, sp.min, sp.max);
      j["gestures"][g][name] = {{"mean", Num(sp.mean)},    {"std", Num(sp.std)},
                                {"subjects", sp.subjects}, {"instances", sp.instances},
                                {"min", Num(sp.min)},      {"max", Num(sp.max)}};
    }
  }
  if (!a.json.empty() && !WriteJson(a.json, j)) return 1;
  if (!a.population.empty()) {
    std::vector<std::string> names;
    for (const auto& d : a.data) names.push_back(fs::path(d).filename().string());
    const sim::Population pop =
        eval::PopulationFrom(st, fmt::format("deixis gesture-stats over {} ({} sequences)",
                                             fmt::join(names, ", "), seqs.size()));
    if (Status w = sim::WritePopulation(a.population, pop); !w.ok()) {
      std::fprintf(stderr, "deixis: %s\n", w.message().c_str());
      return 1;
    }
    std::printf("population: %s\n", a.population.c_str());
  }
  return 0;
}

int Model(const ModelArgs& a) {
  gestures::GestureParams p;
  if (Status st = gestures::ReadGestureParams(a.into, &p); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  const gestures::ModelSource src{a.from, a.begin < 0 ? 0 : a.begin, a.end < 0 ? 0 : a.end};
  Status st;
  size_t len = 0;
  if (a.gesture == "wave") {
    st = gestures::BuildWaveModel(src, p.wave.normalize, &p.wave.model);
    p.wave.source = src;
    len = p.wave.model.size();
  } else if (a.gesture == "nod" || a.gesture == "negate") {
    std::vector<kinect::FaceAngles> faces;
    st = gestures::LoadFaceAngles(src, &faces);
    gestures::HeadParams& h = a.gesture == "nod" ? p.nod : p.negate;
    h.model = gestures::FaceModel(faces, p.face);
    h.source = src;
    len = h.model.size();
  } else {
    std::fprintf(stderr, "deixis: --gesture must be wave, nod or negate\n");
    return 2;
  }
  if (!st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  if (len < 2) {
    std::fprintf(stderr, "deixis: the example gives a model of %zu frames (at F=%d, D=%g)\n", len,
                 p.face.every_f, p.face.threshold_deg);
    return 1;
  }
  if (Status st = gestures::WriteGestureParams(a.into, p); !st.ok()) {
    std::fprintf(stderr, "deixis: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("%s model of %zu frames from %s (frames %d-%d; 0 = its ends) set in %s\n",
              a.gesture.c_str(), len, a.from.c_str(), src.begin, src.end, a.into.c_str());
  return 0;
}

}  // namespace deixis::cli
