// Per-frame cost of the recognisers (Google Benchmark), side by side in one run:
//   BM_Features        both arms' features and eq. 1 for one body, and its axes (their median over
//                      a second, what skeleton_features publishes)
//   BM_DtwBank/m       the whole bank (wave with both arms, nod, negate) with models of m frames,
//                      streaming (O(m) per frame per gesture)
//   BM_WindowedDtw/m   the same four gestures the way the paper's description implies: each new
//                      frame re-aligns the model against the last n = 2m frames (O(m·n) per frame)
//   BM_EveryRecogniser/m  everything at once, as a profile could ask: the DTW wave with both arms
//                      and the wave swings (method "both"), nod and negate by head swings, on a
//                      stream where a hand waves and the head nods (turning points every few
//                      frames)
//   BM_ShippedBank     the recognisers profiles/gestures/people.yaml runs: wave swings with both
//                      hands, nod and negate by head swings, on the same stream
//   BM_ShippedRecognisers  what the shipped profile runs per frame, read from
//                      profiles/gestures/people.yaml itself: that bank and the pointing detector
//                      (pointing_estimator's eq. 8 with its hold window), on the same stream with
//                      the left arm pointing at the floor for three seconds in every six
// The counter `core_share_at_30Hz` is the fraction of one core a 30 Hz stream costs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <deque>
#include <random>

#include "operators/gestures/features.h"
#include "operators/gestures/gesture_bank.h"
#include "operators/gestures/point_detector.h"

namespace {

using namespace deixis;

std::vector<dtw::Feature> WaveModel(int m) {
  std::vector<dtw::Feature> r;
  for (int i = 0; i < m; ++i) {
    const float ph = 2.0f * static_cast<float>(M_PI) * i / m;
    r.push_back({0.4f + 0.2f * std::sin(ph), 1.6f + 0.6f * std::sin(ph), 0});
  }
  return r;
}
std::vector<dtw::Feature> HeadModel(int m) {
  std::vector<dtw::Feature> r;
  for (int i = 0; i < m; ++i) r.push_back({float((i / 4) % 3 - 1), 0, 0});
  return r;
}

gestures::GestureParams Params(int m) {
  gestures::GestureParams p;
  p.wave.model = WaveModel(m);
  p.wave.mu = 2.0f;
  p.nod.model = p.negate.model = HeadModel(m);
  p.nod.mu = p.negate.mu = 3.0f;
  return p;
}

std::vector<gestures::FrameInput> Stream(size_t n) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 0.05f);
  std::uniform_int_distribution<int> tern(-1, 1);
  std::vector<gestures::FrameInput> s(n);
  for (size_t i = 0; i < n; ++i) {
    auto& f = s[i];
    f.index = static_cast<int64_t>(i);
    const float ph = 0.3f * i;
    f.left = {true, 0.5f + noise(rng), 2.8f + noise(rng), 0.2f};
    f.right = {true, 0.4f + 0.2f * std::sin(ph) + noise(rng),
               1.6f + 0.6f * std::sin(ph) + noise(rng), 0.3f};
    f.face_valid = true;
    f.pitch = static_cast<int8_t>(tern(rng));
  }
  return s;
}

void BM_Features(benchmark::State& state) {
  kinect::Skeleton s;
  s.tracked = true;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (int j = 0; j < kinect::kJointCount; ++j) {
    s.joint[j] = {u(rng), 1 + u(rng), 2 + u(rng)};
    s.tracking[j] = kinect::Tracking::kTracked;
  }
  features::FaceFeatureSampler face(4, 10);
  kinect::FaceAngles angles{true, 3, 4, 5};
  features::BodyAxesMedian median;
  for (auto _ : state) {
    // The shoulders move a little every frame, as a tracker's do.
    s.joint[kinect::kShoulderRight].z() += u(rng) * 0.01f;
    auto axes = median.Push(features::ComputeBodyAxes(s));
    benchmark::DoNotOptimize(axes);
    auto l = features::ComputeArm(s, features::Side::kLeft, {});
    auto r = features::ComputeArm(s, features::Side::kRight, {});
    angles.pitch += 0.5f;
    auto f = face.Push(angles);
    benchmark::DoNotOptimize(l);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(f);
  }
  state.counters["core_share_at_30Hz"] = benchmark::Counter(
      state.iterations() / 30.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Features);

void RunBank(benchmark::State& state, const gestures::GestureParams& p,
             const std::vector<gestures::FrameInput>& stream);

void BM_DtwBank(benchmark::State& state) {
  RunBank(state, Params(static_cast<int>(state.range(0))), Stream(4096));
}
BENCHMARK(BM_DtwBank)->Arg(20)->Arg(40)->Arg(60);

// A person waving with the right hand (a 1 Hz bent-elbow wave) and nodding, with noise.
std::vector<gestures::FrameInput> WavingStream(size_t n) {
  std::vector<gestures::FrameInput> s = Stream(n);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0, 0.01f);
  for (size_t i = 0; i < n; ++i) {
    auto& f = s[i];
    const float ph = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / 30.0f;
    f.right.shoulder = {0.18f, 0.45f, 2.5f};
    f.right.elbow = {0.3f, 0.3f, 2.4f};
    f.right.hand = {0.3f + 0.15f * std::sin(ph) + noise(rng), 0.7f + noise(rng), 2.4f + noise(rng)};
    f.left.shoulder = {-0.18f, 0.45f, 2.5f};
    f.left.elbow = {-0.2f, 0.2f, 2.5f};
    f.left.hand = {-0.2f + noise(rng), -0.1f + noise(rng), 2.5f};
    f.face = {true, 8.0f * std::sin(0.7f * ph), 2.0f * noise(rng), noise(rng)};
    f.head_valid = true;
    f.head_pitch = 6.0f * std::sin(0.7f * ph) + 50 * noise(rng);
    f.head_tilt = 50 * noise(rng);
    f.body_valid = true;
  }
  return s;
}

void RunBank(benchmark::State& state, const gestures::GestureParams& p,
             const std::vector<gestures::FrameInput>& stream) {
  gestures::DtwBank bank(p);
  std::vector<gestures::Detection> out;
  size_t i = 0, detections = 0;
  int64_t index = 0;
  for (auto _ : state) {
    gestures::FrameInput f = stream[i];
    f.index = index++;
    out.clear();
    bank.Push(f, &out);
    detections += out.size();
    benchmark::DoNotOptimize(out.data());
    i = (i + 1) % stream.size();
  }
  state.counters["detections"] = static_cast<double>(detections);  // > 0: the recognisers did fire
  state.counters["core_share_at_30Hz"] = benchmark::Counter(
      state.iterations() / 30.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_EveryRecogniser(benchmark::State& state) {
  gestures::GestureParams p = Params(static_cast<int>(state.range(0)));
  p.wave.method = "both";
  p.face.method = "swings";
  RunBank(state, p, WavingStream(4096));
}
BENCHMARK(BM_EveryRecogniser)->Arg(36);

void BM_ShippedBank(benchmark::State& state) {
  gestures::GestureParams p = Params(36);
  p.wave.method = "swings";
  p.face.method = "swings";
  RunBank(state, p, WavingStream(4096));
}
BENCHMARK(BM_ShippedBank);

// WavingStream with the left arm held out towards the floor for 90 frames in every 180, the hand
// still within a few millimetres, as a point made on purpose is (PointParams' cues): the left hand
// rests by its hip in between, and the right hand rests while the left points.
std::vector<gestures::FrameInput> PointingStream(size_t n) {
  std::vector<gestures::FrameInput> s = WavingStream(n);
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0, 0.003f);
  for (size_t i = 0; i < n; ++i) {
    if (i % 180 >= 90) {
      s[i].left.hip_hand = 0.15f;
      continue;
    }
    s[i].right.hip_hand = 0.15f;
    auto& a = s[i].left;
    a.elbow = {-0.45f, 0.25f, 2.25f};
    a.hand = {-0.65f + noise(rng), 0.05f + noise(rng), 2.0f + noise(rng)};
    a.elbow_angle = 2.9f;
    a.hip_hand = 0.55f;
  }
  return s;
}

void BM_ShippedRecognisers(benchmark::State& state) {
  gestures::GestureParams p;
  const Status st =
      gestures::ReadGestureParams(DEIXIS_SOURCE_DIR "/profiles/gestures/people.yaml", &p);
  if (!st.ok()) {
    state.SkipWithError(st.message().c_str());
    return;
  }
  const auto stream = PointingStream(4096);
  gestures::DtwBank bank(p);
  gestures::PointDetector point(p.point);
  std::vector<gestures::Detection> out;
  std::vector<gestures::PointDetector::Event> points;
  size_t i = 0, detections = 0, pointed = 0;
  int64_t index = 0;
  for (auto _ : state) {
    gestures::FrameInput f = stream[i];
    f.index = index++;
    out.clear();
    points.clear();
    bank.Push(f, &out);
    point.Push(f, &points);
    detections += out.size();
    pointed += points.size();
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(points.data());
    i = (i + 1) % stream.size();
  }
  // A pass over the whole stream holds 22 points: none recognised, the figure would time a
  // detector that never gets past its cues.
  if (state.iterations() >= static_cast<benchmark::IterationCount>(stream.size()) && pointed == 0)
    state.SkipWithError("no point recognised in a whole pass over the stream");
  state.counters["detections"] = static_cast<double>(detections);
  state.counters["point_events"] = static_cast<double>(pointed);  // > 0: the holds were seen
  state.counters["core_share_at_30Hz"] = benchmark::Counter(
      state.iterations() / 30.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ShippedRecognisers);

// Full DTW of the model against a window (no subsequence freedom inside the window but its start).
float WindowDtw(const std::vector<dtw::Feature>& r, const std::deque<dtw::Feature>& w,
                const dtw::Distance& d, std::vector<float>& prev, std::vector<float>& cur) {
  const size_t m = r.size();
  std::fill(prev.begin(), prev.end(), 0.0f);  // free start anywhere in the window
  float best = std::numeric_limits<float>::infinity();
  for (const auto& s : w) {
    cur[0] = 0.0f;
    for (size_t i = 1; i <= m; ++i)
      cur[i] = d(r[i - 1], s) + std::min({prev[i - 1], prev[i], cur[i - 1]});
    best = std::min(best, cur[m]);
    std::swap(prev, cur);
  }
  return best;
}

void BM_WindowedDtw(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const auto p = Params(m);
  const auto stream = Stream(4096);
  dtw::Distance wave_d{dtw::Distance::Kind::kWeightedL1, 2, {0.5f, 0.5f, 0}};
  dtw::Distance head_d{dtw::Distance::Kind::kHamming, 3};
  std::deque<dtw::Feature> left, right, face;
  std::vector<float> prev(m + 1), cur(m + 1);
  const size_t n = 2 * static_cast<size_t>(m);
  size_t i = 0;
  for (auto _ : state) {
    const auto& f = stream[i];
    for (auto [q, s] : {std::pair{&left, dtw::Feature{f.left.neck_hand, f.left.elbow_angle, 0}},
                        std::pair{&right, dtw::Feature{f.right.neck_hand, f.right.elbow_angle, 0}},
                        std::pair{&face, dtw::Feature{float(f.pitch), 0, 0}}}) {
      q->push_back(s);
      if (q->size() > n) q->pop_front();
    }
    float c = WindowDtw(p.wave.model, left, wave_d, prev, cur) +
              WindowDtw(p.wave.model, right, wave_d, prev, cur) +
              WindowDtw(p.nod.model, face, head_d, prev, cur) +
              WindowDtw(p.negate.model, face, head_d, prev, cur);
    benchmark::DoNotOptimize(c);
    i = (i + 1) % stream.size();
  }
  state.counters["core_share_at_30Hz"] = benchmark::Counter(
      state.iterations() / 30.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WindowedDtw)->Arg(20)->Arg(40)->Arg(60);

}  // namespace

BENCHMARK_MAIN();
