#include "deploy/simulate_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "deploy/cli_support.h"
#include "graph/registry.h"
#include "messages/messages.h"
#include "operators/simulator/sim_body.h"

namespace deixis::cli {

namespace fs = std::filesystem;

namespace {

double WallS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
Eigen::Vector3f V(const msg::Vec3* v) {
  return v ? Eigen::Vector3f(v->x(), v->y(), v->z()) : Eigen::Vector3f::Zero();
}

}  // namespace

void AttachEpisode(graph::Executor& exec, const graph::GraphSpec& spec, graph::Clock* clock,
                   eval::Episode* e) {
  for (const auto& t : spec.topics) {
    if (t.type == "TruthEvent") {
      (void)exec.Tap(t.name, [e](const graph::MessagePtr& m) {
        const auto* x = m->As<msg::TruthEvent>();
        if (x == nullptr) return;
        if (x->kind() == msg::TruthKind::Scene) {
          e->objects.clear();
          if (x->objects())
            for (const auto* o : *x->objects()) e->objects.push_back(V(&o->position()));
          e->meant = x->meant_object();
        } else if (x->kind() == msg::TruthKind::Gesture) {
          e->truth.push_back(
              {static_cast<eval::GKind>(x->gesture()), x->begin_ns(), x->end_ns(), x->answer_to()});
        } else {
          e->utterances.push_back(
              {x->text() && x->text()->str() == "yes", x->begin_ns(), x->end_ns(), WallS()});
        }
      });
    } else if (t.type == "GestureEvent") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        if (const auto* g = m->As<msg::GestureEvent>())
          e->recognised.push_back(
              {static_cast<eval::GKind>(g->gesture()), clock->NowNs(), WallS()});
      });
    } else if (t.type == "RobotCommand") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        if (const auto* c = m->As<msg::RobotCommand>())
          e->commands.push_back({c->id(), static_cast<int>(c->action()), clock->NowNs(), WallS()});
      });
    } else if (t.type == "RobotStatus") {
      (void)exec.Tap(t.name, [e](const graph::MessagePtr& m) {
        const auto* s = m->As<msg::RobotStatus>();
        if (s == nullptr) return;
        if (s->state() == msg::RobotState::Progress && s->progress() == 0.0f)
          e->started_ns.emplace(s->command_id(), s->header()->stamp_ns());
        if (s->state() == msg::RobotState::Completed)
          e->completed_ns.emplace(s->command_id(), s->header()->stamp_ns());
      });
    } else if (t.type == "PointingTarget") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        if (const auto* p = m->As<msg::PointingTarget>())
          e->targets.push_back({p->status() == msg::PointingStatus::Ok && p->target() != nullptr,
                                V(p->target()), clock->NowNs(), WallS()});
      });
    } else if (t.type == "ObjectCandidates") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        const auto* o = m->As<msg::ObjectCandidates>();
        if (o == nullptr) return;
        eval::Episode::Candidates c{{}, clock->NowNs(), WallS()};
        if (o->candidates())
          for (const auto* k : *o->candidates()) c.centroids.push_back(V(k->centroid()));
        e->candidates.push_back(std::move(c));
      });
    } else if (t.type == "Decision") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        if (const auto* d = m->As<msg::Decision>())
          e->decisions.push_back({static_cast<int>(d->outcome()), V(d->object()), clock->NowNs()});
      });
    } else if (t.type == "Answer") {
      (void)exec.Tap(t.name, [e, clock](const graph::MessagePtr& m) {
        if (const auto* a = m->As<msg::Answer>())
          e->spoken.push_back({static_cast<int>(a->value()), clock->NowNs(), WallS()});
      });
    }
  }
}

namespace {

// One randomised user of the paper's screenplay, as a scenario file. Who they are is drawn from
// the population the recordings measure (sim_body.h DrawStyle); where they stand and where the
// objects lie, from the paper's set-up: objects about 3 m from the sensor, the user facing the
// robot 1.5-2 m to one side of them, pointing mostly with the arm on the objects' side (people do
// not point at what is behind them; the HuPBA users point to their side and front, with the hand
// 0.57 ± 0.19 m from the hip, which a point at the floor just beside the feet does not reach).
std::string DrawScenario(uint64_t seed, int user, double voice_share, const sim::Population& pop,
                         sim::WaveStyle* wave_style) {
  std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(user));
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto normal = [&](double m, double s, double lo, double hi) {
    return std::clamp(std::normal_distribution<double>(m, s)(rng), lo, hi);
  };
  const sim::Defaults style = sim::DrawStyle(rng, pop);
  *wave_style = style.wave_style;
  const double height = normal(1.70, 0.09, 1.45, 1.95);  // adults' stature, both sexes
  const double side = uni(0, 1) < 0.5 ? -1 : 1;
  const double px = side * uni(1.1, 1.5), pz = uni(2.0, 2.6);
  const double sensor = uni(0.6, 0.8);
  // Two or three of the paper's objects (two milk bottles and a cookie box), 0.25 m apart at least.
  std::vector<std::string> kinds = {"bottle", "bottle", "box"};
  std::shuffle(kinds.begin(), kinds.end(), rng);
  if (uni(0, 1) < 0.33) kinds.pop_back();
  std::vector<std::pair<double, double>> at;
  while (at.size() < kinds.size()) {
    const double x = uni(-0.4, 0.4), z = uni(2.9, 3.5);
    bool ok = true;
    for (auto [ox, oz] : at) ok &= std::hypot(ox - x, oz - z) >= 0.25;
    if (ok) at.emplace_back(x, z);
  }
  const int meant = static_cast<int>(uni(0, static_cast<double>(kinds.size()) - 1e-9));
  // The user's right is the sensor's +x: a user at +x has the objects on their left.
  const bool near_arm = uni(0, 1) < 0.85;
  const char* arm = (side > 0) == near_arm ? "left" : "right";
  const bool voice = uni(0, 1) < voice_share;
  const double wave_at = uni(0.5, 1.5);
  const double point_at =
      wave_at + style.wave_s * 1.3 + uni(2.0, 3.5);  // after the robot waved back
  const double nod_after = uni(1.0, 2.5),
               shake_after = nod_after + style.nod_s * 1.3 + uni(1.0, 2.5);
  std::string y = fmt::format(
      "# deixis simulate --seed {} : user {} (generated)\n"
      "sensor_height_m: {:.3f}\nduration_s: 150\nseed: {}\n"
      "person: {{height_m: {:.3f}, x: {:.3f}, z: {:.3f}}}\nobjects:\n",
      seed, user, sensor, seed * 7919 + static_cast<uint64_t>(user), height, px, pz);
  for (size_t i = 0; i < kinds.size(); ++i)
    y += fmt::format("  - {{kind: {}, x: {:.3f}, z: {:.3f}}}\n", kinds[i], at[i].first,
                     at[i].second);
  y += fmt::format(
      "user:\n  answers: {}\n  reaction_s: {:.3f}\n  voice: {{pitch: {}, wpm: {}}}\n"
      "  aim_deg: {{elevation: {:.3f}, azimuth: {:.3f}, overshoot_m: {:.3f}}}\n"
      "  style: {{wave_s: {:.3f}, wave_hz: {:.3f}, wave_swing_rad: {:.3f}, wave_centre_rad: "
      "{:.3f}, nod_s: {:.3f}, nod_hz: {:.3f}, "
      "nod_face_deg: {:.3f}, shake_s: {:.3f}, shake_hz: {:.3f}, shake_face_deg: {:.3f}, "
      "point_hold_s: {:.3f}, "
      "point_elbow_rad: {:.3f}, point_hand_hip_m: {:.3f}, wave_hand_m: {:.3f}, wave_rise: {:.3f}, "
      "wave_style: {}, wave_outward_first: {}}}\n",
      voice ? "voice" : "gesture", normal(0.8, 0.3, 0.3, 2.0), static_cast<int>(uni(20, 80)),
      static_cast<int>(uni(130, 190)), normal(0, 2.0, -6, 6), normal(0, 2.0, -6, 6),
      normal(0.10, 0.08, -0.1, 0.35), style.wave_s, style.wave_hz, style.wave_swing_rad,
      style.wave_centre_rad, style.nod_s, style.nod_hz, style.nod_face_deg, style.shake_s,
      style.shake_hz, style.shake_face_deg, style.point_hold_s, style.point_elbow_rad,
      style.point_hand_hip_m, style.wave_hand_m, style.wave_rise,
      sim::WaveStyleName(style.wave_style), style.wave_outward_first ? 1 : 0);
  y += fmt::format(
      "screenplay:\n  - {{at_s: {:.3f}, do: wave, arm: {}}}\n  - {{at_s: {:.3f}, do: point, "
      "object: {}, arm: {}}}\n"
      "  - {{after_done_s: {:.3f}, do: nod}}\n  - {{after_done_s: {:.3f}, do: shake}}\n",
      wave_at, arm, point_at, meant, arm, nod_after, shake_after);
  return y;
}

struct Stat {
  std::vector<double> v;
  double Mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  }
  double Std() const {
    if (v.size() < 2) return NAN;
    const double m = Mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  }
  double P95() const {
    if (v.empty()) return NAN;
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    return s[std::min(s.size() - 1, static_cast<size_t>(std::ceil(0.95 * s.size())) - 1)];
  }
  nlohmann::json Json() const {
    auto num = [](double x) {
      return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
    };
    return {{"n", v.size()}, {"mean", num(Mean())}, {"std", num(Std())}, {"p95", num(P95())}};
  }
};

}  // namespace

int Simulate(const SimulateOptions& o) {
  if (o.users < 1) {
    std::fprintf(stderr, "deixis simulate: --users must be at least 1\n");
    return 2;
  }
  const std::string profile = fs::absolute(o.profile).string();
  const fs::path out = o.out_dir.empty()
                           ? fs::temp_directory_path() / fmt::format("deixis-simulate-{}", o.seed)
                           : fs::path(o.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "deixis simulate: cannot make %s: %s\n", out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  sim::Population pop;
  if (Status st = sim::ReadPopulation(o.population, &pop); !st.ok()) {
    std::fprintf(stderr, "deixis simulate: %s\n", st.message().c_str());
    return 1;
  }
  std::vector<eval::EpisodeScore> scores(o.users);
  std::vector<std::string> errors(o.users);
  std::vector<sim::WaveStyle> wave_style(o.users);
  std::atomic<int> next{0}, done{0};
  std::mutex print_mu;
  const double t_start = WallS();
  auto worker = [&] {
    for (int i; (i = next.fetch_add(1)) < o.users;) {
      const fs::path dir = out / fmt::format("user_{:03d}", i);
      fs::create_directories(dir);
      const std::string scenario = DrawScenario(o.seed, i, o.voice_share, pop, &wave_style[i]);
      std::ofstream(dir / "scenario.yaml") << scenario;
      std::ofstream(dir / "profile.yaml")
          << "# deixis simulate: user " << i << "; replay with `deixis run "
          << (dir / "profile.yaml").string() << " --fast`\n"
          << "extends: " << profile
          << "\nname: simulate\noperators:\n  ingest:\n    params:\n      scenario: scenario.yaml\n"
          << "      truth: ground_truth.json\n  actuation:\n    params:\n      speech_out: none\n";
      graph::GraphSpec spec;
      std::vector<graph::ProfileError> perr;
      if (!graph::LoadProfile((dir / "profile.yaml").string(), graph::Registry::Global(), &spec,
                              &perr)) {
        errors[i] = perr.empty() ? "cannot load the profile" : perr[0].ToString();
        continue;
      }
      graph::VirtualClock clock;
      graph::ExecutorOptions opt;
      opt.mode = graph::ExecutorOptions::Mode::kSingle;
      opt.clock = &clock;
      opt.quiet = true;
      std::unique_ptr<graph::Executor> exec;
      if (auto st = graph::Executor::Create(spec, graph::Registry::Global(), opt, &exec);
          !st.ok()) {
        errors[i] = st.message();
        continue;
      }
      eval::Episode ep;
      AttachEpisode(*exec, spec, &clock, &ep);
      if (auto st = exec->Run(); !st.ok()) {
        errors[i] = st.message();
        continue;
      }
      scores[i] = eval::ScoreEpisode(ep);
      const int n = ++done;
      std::lock_guard<std::mutex> lk(print_mu);
      if (isatty(2) && (n % 10 == 0 || n == o.users))
        std::fprintf(stderr, "\r  %d/%d users", n, o.users);
    }
  };
  const int threads = std::max(
      1, o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int k = 0; k < std::min(threads, o.users); ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (isatty(2)) std::fprintf(stderr, "\n");
  const double wall = WallS() - t_start;
  int failed_runs = 0;
  for (int i = 0; i < o.users; ++i)
    if (!errors[i].empty()) {
      ++failed_runs;
      if (failed_runs <= 3)
        std::fprintf(stderr, "deixis simulate: user %d: %s\n", i, errors[i].c_str());
    }
  if (failed_runs == o.users) return 1;

  // Table 2: per gesture, response time and recognition rate; object detection.
  struct Row {
    int performed = 0, recognised = 0;
    Stat response;
  };
  std::map<std::string, Row> rows;
  Stat detection_ms, pointing_error;
  int attempts = 0, successes = 0, false_gestures = 0, utter = 0, utter_ok = 0;
  std::map<std::string, int> false_by_kind;
  Stat voice_response;
  std::map<std::string, int> failures;
  for (const auto& c : eval::FailureCauses()) failures[c] = 0;
  for (int i = 0; i < o.users; ++i) {
    if (!errors[i].empty()) continue;
    const auto& s = scores[i];
    for (const auto& g : s.gestures) {
      Row& r = rows[eval::GKindName(g.kind)];
      ++r.performed;
      r.recognised += g.recognised;
      if (g.response_s) r.response.v.push_back(*g.response_s);
    }
    false_gestures += s.false_gestures;
    for (const auto& [k, n] : s.false_by_kind) false_by_kind[k] += n;
    utter += s.utterances;
    utter_ok += s.utterances_understood;
    for (double x : s.voice_response_s) voice_response.v.push_back(x);
    if (s.attempted) {
      ++attempts;
      successes += s.success;
      if (!s.failure.empty()) ++failures[s.failure];
    }
    if (s.detection_ms) detection_ms.v.push_back(*s.detection_ms);
    if (s.pointing_error_m) pointing_error.v.push_back(*s.pointing_error_m);
  }
  const int ran = o.users - failed_runs;
  std::printf(
      "deixis simulate: %d users (seed %llu), %.1f s wall on %d threads; scenarios in %s\n\n", ran,
      static_cast<unsigned long long>(o.seed), wall, std::min(threads, o.users), out.c_str());
  std::printf("Table 2 (simulated)  response time (s)       recognition      paper (30 tests)\n");
  const std::map<std::string, std::pair<std::string, std::string>> paper = {
      {"wave", {"1.72 ± 0.62", "83.33%"}},
      {"point_at", {"1.91 ± 0.67", "96.67%"}},
      {"nod", {"1.99 ± 0.49", "73.33%"}},
      {"negate", {"1.47 ± 0.47", "33.33%"}}};
  for (const char* k : {"wave", "point_at", "nod", "negate"}) {
    const Row& r = rows[k];
    std::printf("  %-10s %6.2f ± %4.2f (p95 %5.2f)   %6.2f%% (%d/%d)   %s, %s\n", k,
                r.response.Mean(), r.response.Std(), r.response.P95(),
                r.performed ? 100.0 * r.recognised / r.performed : NAN, r.recognised, r.performed,
                paper.at(k).first.c_str(), paper.at(k).second.c_str());
  }
  if (utter > 0)
    std::printf("  %-10s %6.2f ± %4.2f (p95 %5.2f)   %6.2f%% (%d/%d)   (not in the paper)\n",
                "voice", voice_response.Mean(), voice_response.Std(), voice_response.P95(),
                100.0 * utter_ok / utter, utter_ok, utter);
  std::printf("  %-10s %6.1f ± %4.1f ms (p95 %5.1f)  %6.2f%% (%d/%d)   0.53 ± 0.29 s, 63.33%%\n",
              "object", detection_ms.Mean(), detection_ms.Std(), detection_ms.P95(),
              attempts ? 100.0 * successes / attempts : NAN, successes, attempts);
  std::printf("  pointed location to the object meant: %.3f ± %.3f m (p95 %.3f, n %zu)\n",
              pointing_error.Mean(), pointing_error.Std(), pointing_error.P95(),
              pointing_error.v.size());
  std::string by_kind;
  for (const auto& [k, n] : false_by_kind)
    by_kind += fmt::format("{}{} {}", by_kind.empty() ? "" : ", ", k, n);
  std::printf("  gestures recognised that nobody made: %d%s\n\n", false_gestures,
              by_kind.empty() ? "" : (" (" + by_kind + ")").c_str());
  std::printf("Table 3 (simulated)  failures by cause       paper\n");
  const std::map<std::string, std::string> paper3 = {
      {"point_not_recognised", "(in Table 2)"},
      {"wrong_pointing_location", "3.33%"},
      {"object_not_detected_or_wrong_object", "16.67%"},
      {"disambiguation_failure", "3.33%"},
      {"navigation_error", "13.33%"}};
  for (const auto& c : eval::FailureCauses())
    std::printf("  %-36s %6.2f%% (%d)   %s\n", c.c_str(),
                attempts ? 100.0 * failures[c] / attempts : NAN, failures[c], paper3.at(c).c_str());
  if (failed_runs) std::printf("  runs that failed to run: %d (first errors above)\n", failed_runs);

  if (!o.json.empty()) {
    nlohmann::json j;
    j["users"] = ran;
    j["seed"] = o.seed;
    j["failed_runs"] = failed_runs;
    j["wall_s"] = wall;
    for (const char* k : {"wave", "point_at", "nod", "negate"}) {
      const Row& r = rows[k];
      j["gestures"][k] = {
          {"performed", r.performed},
          {"recognised", r.recognised},
          {"recognition_rate", r.performed ? nlohmann::json(1.0 * r.recognised / r.performed)
                                           : nlohmann::json(nullptr)},
          {"response_s", r.response.Json()}};
    }
    j["voice_answers"] = {
        {"spoken", utter}, {"understood", utter_ok}, {"response_s", voice_response.Json()}};
    j["object_detection"] = {{"attempts", attempts},
                             {"successes", successes},
                             {"success_rate", attempts ? nlohmann::json(1.0 * successes / attempts)
                                                       : nlohmann::json(nullptr)},
                             {"time_ms", detection_ms.Json()}};
    j["pointing_error_m"] = pointing_error.Json();
    j["false_gestures"] = false_gestures;
    j["false_gestures_by_kind"] = false_by_kind;
    j["failures"] = failures;
    // Each user's outcome, to find and replay the ones that failed (`deixis run
    // OUT/user_NNN/profile.yaml --fast`).
    j["per_user"] = nlohmann::json::array();
    for (int i = 0; i < o.users; ++i) {
      nlohmann::json u = {{"user", i},
                          {"dir", fmt::format("user_{:03d}", i)},  // under --out
                          {"wave_style", sim::WaveStyleName(wave_style[i])}};
      if (!errors[i].empty()) {
        u["error"] = errors[i];
      } else {
        const auto& sc = scores[i];
        u["gestures"] = nlohmann::json::array();
        for (const auto& g : sc.gestures)
          u["gestures"].push_back(
              {{"gesture", eval::GKindName(g.kind)},
               {"recognised", g.recognised},
               {"response_s", g.response_s ? nlohmann::json(*g.response_s) : nlohmann::json()}});
        u["success"] = sc.success;
        u["failure"] = sc.failure.empty() ? nlohmann::json() : nlohmann::json(sc.failure);
        u["false_gestures"] = sc.false_gestures;
      }
      j["per_user"].push_back(std::move(u));
    }
    if (!WriteJson(o.json, j)) return 1;
  }
  return failed_runs ? 1 : 0;
}

}  // namespace deixis::cli
