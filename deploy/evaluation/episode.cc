#include "deploy/evaluation/episode.h"

#include <algorithm>
#include <limits>

namespace deixis::eval {

const char* GKindName(GKind k) {
  switch (k) {
    case GKind::kWave:
      return "wave";
    case GKind::kNod:
      return "nod";
    case GKind::kNegate:
      return "negate";
    case GKind::kPointAt:
      return "point_at";
  }
  return "?";
}

const std::vector<std::string>& FailureCauses() {
  static const std::vector<std::string> causes = {"point_not_recognised", "wrong_pointing_location",
                                                  "object_not_detected_or_wrong_object",
                                                  "disambiguation_failure", "navigation_error"};
  return causes;
}

namespace {
constexpr int64_t kLateNs = 2'000'000'000;  // an event may end up to 2 s after the gesture
constexpr float kSameObjectM = 0.15f;
constexpr int kShowObject = 5;  // msg::RobotAction::ShowObject

float FloorDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// When the robot started its response to something recognised at `at` (wall time `wall`): the
// first command issued at or after it. The measured compute between the two taps is added to the
// (virtual or steady) clock's difference.
std::optional<double> ResponseStart(const Episode& e, int64_t at, double wall, double* compute_s) {
  for (const auto& c : e.commands) {
    if (c.at_ns < at) continue;
    if (c.at_ns > at + 1'000'000'000) return std::nullopt;  // not a response to it
    auto s = e.started_ns.find(c.id);
    if (s == e.started_ns.end()) return std::nullopt;
    *compute_s = std::max(0.0, c.wall_s - wall);
    return s->second / 1e9;
  }
  return std::nullopt;
}
}  // namespace

EpisodeScore ScoreEpisode(const Episode& e, float radius_m) {
  EpisodeScore sc;
  std::vector<bool> used(e.recognised.size(), false);
  int64_t point_seen_at = -1;
  for (const auto& t : e.truth) {
    GestureOutcome o;
    o.kind = t.kind;
    o.is_answer = t.answer_to != 0;
    for (size_t i = 0; i < e.recognised.size(); ++i) {
      const auto& r = e.recognised[i];
      if (used[i] || r.kind != t.kind || r.at_ns < t.begin_ns || r.at_ns > t.end_ns + kLateNs)
        continue;
      used[i] = true;
      o.recognised = true;
      double compute = 0;
      if (auto start = ResponseStart(e, r.at_ns, r.wall_s, &compute)) {
        const double from = (t.kind == GKind::kPointAt ? t.begin_ns : t.end_ns) / 1e9;
        o.response_s = *start - from + compute;
      }
      if (t.kind == GKind::kPointAt && point_seen_at < 0) point_seen_at = r.at_ns;
      break;
    }
    sc.gestures.push_back(o);
  }
  for (size_t i = 0; i < e.recognised.size(); ++i)
    if (!used[i]) {
      ++sc.false_gestures;
      ++sc.false_by_kind[GKindName(e.recognised[i].kind)];
    }
  // Voiced answers: the spoken Answer that followed each utterance.
  for (const auto& u : e.utterances) {
    ++sc.utterances;
    for (const auto& a : e.spoken) {
      if (a.at_ns < u.end_ns || a.at_ns > u.end_ns + kLateNs) continue;
      if (a.value == (u.yes ? 1 : 0)) {
        ++sc.utterances_understood;
        double compute = 0;
        if (auto start = ResponseStart(e, a.at_ns, a.wall_s, &compute))
          sc.voice_response_s.push_back(*start - u.end_ns / 1e9 + compute +
                                        std::max(0.0, a.wall_s - u.wall_s));
      }
      break;
    }
  }

  sc.attempted = std::any_of(e.truth.begin(), e.truth.end(),
                             [](const auto& t) { return t.kind == GKind::kPointAt; });
  if (!sc.attempted || e.meant < 0 || e.meant >= static_cast<int>(e.objects.size())) return sc;
  const Eigen::Vector3f object = e.objects[e.meant];
  if (point_seen_at < 0) {
    sc.failure = "point_not_recognised";
    return sc;
  }
  const Episode::Target* target = nullptr;
  for (const auto& t : e.targets)
    if (t.at_ns >= point_seen_at) {
      target = &t;
      break;
    }
  if (target != nullptr && target->ok) sc.pointing_error_m = FloorDistance(target->point, object);
  if (target == nullptr || !target->ok || *sc.pointing_error_m > radius_m) {
    sc.failure = "wrong_pointing_location";
    return sc;
  }
  const Episode::Candidates* cands = nullptr;
  for (const auto& c : e.candidates)
    if (c.at_ns >= target->at_ns) {
      cands = &c;
      break;
    }
  if (cands != nullptr) sc.detection_ms = std::max(0.0, (cands->wall_s - target->wall_s) * 1e3);
  const bool found =
      cands != nullptr &&
      std::any_of(cands->centroids.begin(), cands->centroids.end(), [&](const Eigen::Vector3f& c) {
        return FloorDistance(c, object) <= kSameObjectM;
      });
  if (!found) {
    sc.failure = "object_not_detected_or_wrong_object";
    return sc;
  }
  const Episode::Decision* d = nullptr;
  for (const auto& x : e.decisions)
    if (x.at_ns >= target->at_ns) {
      d = &x;
      break;
    }
  if (d == nullptr || d->outcome != 0 || FloorDistance(d->object, object) > kSameObjectM) {
    sc.failure = "disambiguation_failure";
    return sc;
  }
  bool shown = false;
  for (const auto& c : e.commands)
    if (c.action == kShowObject && c.at_ns >= target->at_ns && e.completed_ns.count(c.id))
      shown = true;
  if (!shown) {
    sc.failure = "navigation_error";
    return sc;
  }
  sc.success = true;
  return sc;
}

}  // namespace deixis::eval
