#include "tests/graph/test_operators.h"

#include <fmt/format.h>

#include <chrono>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "graph/registry.h"
#include "operators/speech/speech.h"

namespace deixis::testing {

graph::VirtualClock* g_work_clock = nullptr;

Recorder& TheRecorder() {
  static Recorder r;
  return r;
}

namespace {

// Simulated work: advances the virtual clock, or sleeps on the steady one.
void Work(double ms) {
  if (ms <= 0) return;
  if (g_work_clock != nullptr) {
    g_work_clock->AdvanceBy(static_cast<int64_t>(ms * 1e6));
  } else {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(ms * 1e3)));
  }
}

flatbuffers::Offset<msg::DepthFrame> MakeFrame(graph::Context& ctx,
                                               const graph::Output<msg::DepthFrame>& port,
                                               uint32_t index, int64_t payload_bytes) {
  auto& fbb = ctx.builder(port);
  uint16_t* data = nullptr;
  auto vec = fbb.CreateUninitializedVector(static_cast<size_t>(payload_bytes / 2), &data);
  for (int64_t i = 0; i < payload_bytes / 2; ++i) data[i] = static_cast<uint16_t>(index + i);
  auto hdr = ctx.MakeHeader(port, ctx.NowNs());
  return msg::CreateDepthFrame(fbb, hdr, index, 0, 0, nullptr, vec);
}

class TestSource final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::DepthFrame> kOut{"out", "numbered frames"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_source", "test: numbered frames at a fixed period")
        .Out(kOut)
        .Int("count", 10, 0, 1'000'000'000, "", "frames to emit")
        .Double("period_ms", 10, 0.001, 1e6, "ms", "time between timer calls")
        .Int("burst", 1, 1, 1000, "", "frames per timer call")
        .Int("payload_bytes", 16, 0, 16 << 20, "B", "payload size")
        .Int("silent_after", -1, -1, 1'000'000'000, "", "emit nothing after this many frames")
        .Double("start_ms", 0, 0, 1e6, "ms",
                "the first frame this long after Open (a DDS reader elsewhere matches first)")
        .Build();
  }
  explicit TestSource(const graph::Params& p)
      : count_(p.GetInt("count")),
        period_ns_(static_cast<int64_t>(p.GetDouble("period_ms") * 1e6)),
        burst_(p.GetInt("burst")),
        payload_(p.GetInt("payload_bytes")),
        silent_after_(p.GetInt("silent_after")),
        start_ns_(static_cast<int64_t>(p.GetDouble("start_ms") * 1e6)) {}
  Status Open(graph::Context& ctx) override {
    t0_ = ctx.NowNs() + start_ns_;
    ctx.ScheduleAt(t0_);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    for (int64_t b = 0; b < burst_ && index_ < count_; ++b, ++index_) {
      if (silent_after_ >= 0 && index_ >= silent_after_) continue;
      auto frame = MakeFrame(ctx, kOut, static_cast<uint32_t>(index_), payload_);
      {
        auto& fbb = ctx.builder(kOut);
        const uint8_t* last = fbb.GetCurrentBufferPointer() + fbb.GetSize() - 1;
        std::lock_guard<std::mutex> lk(TheRecorder().mu);
        TheRecorder().seen[ctx.name()].push_back({last, static_cast<uint32_t>(index_), 0,
                                                  ctx.NowNs(), last, std::this_thread::get_id()});
      }
      ctx.Emit(kOut, frame);
    }
    if (index_ >= count_) return EndOfStream();
    ++ticks_;
    ctx.ScheduleAt(t0_ + ticks_ * period_ns_);
    return OkStatus();
  }

 private:
  int64_t count_, period_ns_, burst_, payload_, silent_after_, start_ns_;
  int64_t index_ = 0, ticks_ = 0, t0_ = 0;
};
DEIXIS_REGISTER_OPERATOR(TestSource);

class TestRelay final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::DepthFrame> kIn{"in", "frames"};
  static constexpr graph::Output<msg::DepthFrame> kOut{"out", "the same frames, re-emitted"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_relay", "test: re-emits each frame after some work")
        .In(kIn)
        .Out(kOut)
        .Double("work_ms", 0, 0, 1e6, "ms", "work per message")
        .Int("work_every", 1, 1, 1'000'000, "", "only every n-th message takes work_ms")
        .Int("fail_every", 0, 0, 1'000'000, "", "reject every n-th frame with an error (0: never)")
        .Build();
  }
  explicit TestRelay(const graph::Params& p)
      : work_ms_(p.GetDouble("work_ms")),
        every_(p.GetInt("work_every")),
        fail_every_(p.GetInt("fail_every")) {}
  Status Process(graph::Context& ctx) override {
    const msg::DepthFrame* f = ctx.Get(kIn);
    if (f == nullptr) return Internal("relay got no frame");
    if (fail_every_ > 0 && f->frame_index() % fail_every_ == 0)
      return InvalidArgument(fmt::format("frame {} rejected", f->frame_index()));
    if (n_++ % every_ == 0) Work(work_ms_);
    auto& fbb = ctx.builder(kOut);
    auto hdr = ctx.MakeHeader(kOut, f->header()->stamp_ns());
    ctx.Emit(kOut, msg::CreateDepthFrame(fbb, hdr, f->frame_index()));
    return OkStatus();
  }

 private:
  double work_ms_;
  int64_t every_, fail_every_, n_ = 0;
};
DEIXIS_REGISTER_OPERATOR(TestRelay);

class TestSink final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::DepthFrame> kIn{"in", "frames"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_sink", "test: records what it is handed")
        .In(kIn)
        .Double("work_ms", 0, 0, 1e6, "ms", "work per message")
        .Build();
  }
  explicit TestSink(const graph::Params& p) : work_ms_(p.GetDouble("work_ms")) {}
  Status Process(graph::Context& ctx) override {
    const msg::DepthFrame* f = ctx.Get(kIn);
    {
      std::lock_guard<std::mutex> lk(TheRecorder().mu);
      TheRecorder().seen[ctx.name()].push_back(
          {ctx.input()->data(), f->frame_index(), f->header()->seq(), ctx.NowNs(),
           ctx.input()->data() + ctx.input()->size() - 1, std::this_thread::get_id()});
    }
    Work(work_ms_);
    return OkStatus();
  }
  Status Close(graph::Context& ctx) override {
    std::lock_guard<std::mutex> lk(TheRecorder().mu);
    TheRecorder().closed[ctx.name()] = true;
    return OkStatus();
  }

 private:
  double work_ms_;
};
DEIXIS_REGISTER_OPERATOR(TestSink);

class TestGestures final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::GestureEvent> kOut{"gestures", "a wave every period"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_gestures", "test: a gesture event every period")
        .Out(kOut)
        .Int("count", 5, 0, 1'000'000, "", "events")
        .Double("period_ms", 100, 0.001, 1e6, "ms", "between events")
        .Build();
  }
  explicit TestGestures(const graph::Params& p)
      : count_(p.GetInt("count")),
        period_ns_(static_cast<int64_t>(p.GetDouble("period_ms") * 1e6)) {}
  Status Open(graph::Context& ctx) override {
    ctx.ScheduleAt(ctx.NowNs() + period_ns_);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (n_ >= count_) return EndOfStream();
    auto& fbb = ctx.builder(kOut);
    const int64_t now = ctx.NowNs();
    auto hdr = ctx.MakeHeader(kOut, now);  // the gesture ends now
    ctx.Emit(kOut, msg::CreateGestureEvent(fbb, hdr, msg::GestureKind::Wave, msg::Arm::Right, 0, 0,
                                           now - 1'000'000'000, now, 1.0f));
    ++n_;
    ctx.ScheduleAt(now + period_ns_);
    return OkStatus();
  }

 private:
  int64_t count_, period_ns_, n_ = 0;
};
DEIXIS_REGISTER_OPERATOR(TestGestures);

class TestResponder final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::GestureEvent> kIn{"gestures", "gestures"};
  static constexpr graph::Output<msg::RobotCommand> kOut{"commands", "a wave back per gesture"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_responder", "test: answers each gesture after some work")
        .In(kIn)
        .Out(kOut)
        .Double("work_ms", 0, 0, 1e6, "ms", "before answering")
        .Int("answers", 1, 0, 10, "", "commands per gesture")
        .Build();
  }
  explicit TestResponder(const graph::Params& p)
      : work_ms_(p.GetDouble("work_ms")), answers_(p.GetInt("answers")) {}
  Status Process(graph::Context& ctx) override {
    Work(work_ms_);
    for (int64_t i = 0; i < answers_; ++i) {
      auto& fbb = ctx.builder(kOut);
      auto hdr = ctx.MakeHeader(kOut, ctx.NowNs());
      ctx.Emit(kOut, msg::CreateRobotCommand(fbb, hdr, id_++, msg::RobotAction::WaveBack));
    }
    return OkStatus();
  }

 private:
  double work_ms_;
  int64_t answers_;
  uint32_t id_ = 0;
};
DEIXIS_REGISTER_OPERATOR(TestResponder);

}  // namespace
}  // namespace deixis::testing

// ---- scene sources for the segmenter ----

#include "operators/simulator/synthetic_scene.h"

namespace deixis::testing {
namespace {

// Depth frames of the paper's scene (floor 0.7 m down, two bottles and a box at 3 m), every period.
class TestDepthScene final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::DepthFrame> kOut{"depth", "rendered depth frames"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_depth_scene", "test: rendered Kinect v2 depth frames")
        .Out(kOut)
        .Int("count", 3, 1, 1000, "", "frames")
        .Double("tilt_deg", 0, -90, 90, "deg", "floor tilt about x")
        .Bool("corrupt", false, "send frames whose pixel count does not match their size")
        .Build();
  }
  explicit TestDepthScene(const graph::Params& p)
      : count_(p.GetInt("count")),
        tilt_(static_cast<float>(p.GetDouble("tilt_deg"))),
        corrupt_(p.GetBool("corrupt")) {}
  Status Open(graph::Context& ctx) override {
    const seg::Intrinsics k{365, 365, 256, 212};
    depth_ = seg::RenderBoxes(512, 424, k, 0.7f,
                              {seg::BoxOnFloor(-0.25f, 2.9f, 0.08f, 0.08f, 0.25f, 0.7f),
                               seg::BoxOnFloor(0.0f, 3.0f, 0.08f, 0.08f, 0.25f, 0.7f),
                               seg::BoxOnFloor(0.28f, 2.95f, 0.20f, 0.06f, 0.30f, 0.7f)},
                              tilt_);
    ctx.ScheduleAt(ctx.NowNs());
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (n_ >= count_) return EndOfStream();
    auto& fbb = ctx.builder(kOut);
    auto data = fbb.CreateVector(depth_.data(), corrupt_ ? depth_.size() / 2 : depth_.size());
    const msg::Intrinsics k(365, 365, 256, 212);
    auto hdr = ctx.MakeHeader(kOut, ctx.NowNs());
    ctx.Emit(kOut, msg::CreateDepthFrame(fbb, hdr, static_cast<uint32_t>(n_), 512, 424, &k, data));
    ++n_;
    ctx.ScheduleAt(ctx.NowNs() + 33'000'000);
    return OkStatus();
  }

 private:
  int64_t count_;
  float tilt_;
  bool corrupt_;
  int64_t n_ = 0;
  std::vector<uint16_t> depth_;
};
DEIXIS_REGISTER_OPERATOR(TestDepthScene);

// One pointed location, some time after the start.
class TestTarget final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::PointingTarget> kOut{"target", "a pointed location"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_target", "test: one pointed location")
        .Out(kOut)
        .Double("x", 0, -10, 10, "m", "")
        .Double("z", 3, 0, 20, "m", "")
        .Double("at_ms", 100, 0, 1e6, "ms", "when")
        .Build();
  }
  explicit TestTarget(const graph::Params& p)
      : x_(static_cast<float>(p.GetDouble("x"))),
        z_(static_cast<float>(p.GetDouble("z"))),
        at_(static_cast<int64_t>(p.GetDouble("at_ms") * 1e6)) {}
  Status Open(graph::Context& ctx) override {
    ctx.ScheduleAt(ctx.NowNs() + at_);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (sent_) return EndOfStream();
    sent_ = true;
    auto& fbb = ctx.builder(kOut);
    auto hdr = ctx.MakeHeader(kOut, ctx.NowNs());
    const msg::Vec3 hand(0.3f, 0.2f, 2.0f), dir(0, -0.7f, 0.7f), target(x_, -0.7f, z_);
    ctx.Emit(kOut, msg::CreatePointingTarget(fbb, hdr, msg::PointingStatus::Ok, msg::Arm::Right,
                                             &hand, &dir, &target, ctx.NowNs()));
    return OkStatus();
  }

 private:
  float x_, z_;
  int64_t at_;
  bool sent_ = false;
};
DEIXIS_REGISTER_OPERATOR(TestTarget);

// Utterances, one every 100 ms: "yes" spoken by espeak-ng, then two that no microphone gives (an
// empty one and one at 1 Hz), then "no".
class TestAudio final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::AudioFrame> kOut{"audio", "utterances"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_audio", "test: spoken and malformed utterances")
        .Out(kOut)
        .Build();
  }
  explicit TestAudio(const graph::Params&) {}
  Status Open(graph::Context& ctx) override {
    DEIXIS_RETURN_IF_ERROR(speech::Synthesize("yes", 150, 50, &yes_));
    DEIXIS_RETURN_IF_ERROR(speech::Synthesize("no", 150, 50, &no_));
    ctx.ScheduleAt(ctx.NowNs() + 100'000'000);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (n_ == 4) return EndOfStream();
    const speech::Audio bad1{16000, {}}, bad2{1, std::vector<int16_t>(1000, 5)};
    const speech::Audio& a = n_ == 0 ? yes_ : n_ == 1 ? bad1 : n_ == 2 ? bad2 : no_;
    ++n_;
    auto& fbb = ctx.builder(kOut);
    auto samples = fbb.CreateVector(a.samples);
    auto hdr = ctx.MakeHeader(kOut, ctx.NowNs());
    ctx.Emit(kOut, msg::CreateAudioFrame(fbb, hdr, static_cast<uint32_t>(a.rate), samples));
    ctx.ScheduleAt(ctx.NowNs() + 100'000'000);
    return OkStatus();
  }

 private:
  speech::Audio yes_, no_;
  int n_ = 0;
};
DEIXIS_REGISTER_OPERATOR(TestAudio);

}  // namespace
}  // namespace deixis::testing

namespace deixis::testing {
namespace {
// Robot commands as a stranger or a broken dialogue might send them (actuation_test.cc): one every
// `every_ms`, `count` in all, from a seeded generator: any action byte (mostly the known ones),
// goals finite and near, far, huge, NaN or infinite, or missing; Says empty, short, of 400
// characters, or without text; bursts of Says.
class TestRobotCommands final : public graph::Operator {
 public:
  static constexpr graph::Output<msg::RobotCommand> kOut{"commands",
                                                         "random and malformed robot commands"};
  static graph::Contract GetContract() {
    return graph::ContractBuilder("test_robot_commands",
                                  "test: random and malformed robot commands")
        .Out(kOut)
        .Int("count", 500, 1, 100000, "commands", "")
        .Int("seed", 1, 0, 1000000, "", "")
        .Double("every_ms", 20, 0.1, 1000, "ms", "")
        .Build();
  }
  explicit TestRobotCommands(const graph::Params& p)
      : count_(static_cast<int>(p.GetInt("count"))),
        rng_(static_cast<uint32_t>(p.GetInt("seed"))),
        every_(static_cast<int64_t>(p.GetDouble("every_ms") * 1e6)) {}
  Status Open(graph::Context& ctx) override {
    ctx.ScheduleAt(ctx.NowNs() + every_);
    return OkStatus();
  }
  Status OnTimer(graph::Context& ctx) override {
    if (sent_ >= count_) return EndOfStream();
    std::uniform_real_distribution<float> u(0, 1);
    auto& fbb = ctx.builder(kOut);
    auto hdr = ctx.MakeHeader(kOut, ctx.NowNs());
    const float a = u(rng_);
    const uint8_t action =
        a < 0.85f ? static_cast<uint8_t>(rng_() % 7) : static_cast<uint8_t>(rng_() % 256);
    const float g = u(rng_);
    const float inf = std::numeric_limits<float>::infinity(),
                nan = std::numeric_limits<float>::quiet_NaN();
    auto coord = [&](float range) { return (u(rng_) * 2 - 1) * range; };
    msg::Vec3 goal(coord(3), coord(0.5f), coord(3) + 2);
    if (g < 0.15f)
      goal = msg::Vec3(coord(30), coord(30), coord(30));
    else if (g < 0.2f)
      goal = msg::Vec3(coord(3), 1e30f, 2);
    else if (g < 0.25f)
      goal = msg::Vec3(nan, 0, 2);
    else if (g < 0.3f)
      goal = msg::Vec3(1, -inf, inf);
    const bool has_goal = g < 0.95f;
    const float t = u(rng_);
    flatbuffers::Offset<flatbuffers::String> text = 0;
    if (t < 0.6f)
      text = fbb.CreateString("Hello " + std::to_string(sent_));
    else if (t < 0.7f)
      text = fbb.CreateString(std::string(400, 'a'));
    else if (t < 0.8f)
      text = fbb.CreateString("");
    ctx.Emit(kOut, msg::CreateRobotCommand(fbb, hdr, static_cast<uint32_t>(1000 + sent_),
                                           static_cast<msg::RobotAction>(action),
                                           has_goal ? &goal : nullptr, text));
    ++sent_;
    // Now and then a burst: the next command comes at once.
    ctx.ScheduleAt(ctx.NowNs() + (u(rng_) < 0.2f ? 1 : every_));
    return OkStatus();
  }

 private:
  int count_, sent_ = 0;
  std::mt19937 rng_;
  int64_t every_;
};
DEIXIS_REGISTER_OPERATOR(TestRobotCommands);
}  // namespace
}  // namespace deixis::testing
