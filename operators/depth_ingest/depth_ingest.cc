#include "operators/depth_ingest/depth_ingest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graph/options.h"
#include "graph/registry.h"
#include "operators/body/body_convert.h"
#include "operators/datasets/kinect_v1_readers.h"
#include "operators/simulator/sim_render.h"

namespace deixis::ops {

namespace {
using Options = DepthIngest::Options;
const graph::OptionsSpec<Options>& Spec() {
  static const auto* s =
      &(new graph::OptionsSpec<Options>())
           ->String("source", &Options::source, {"recording", "sim", "external"},
                    "where frames come from (external: a tracker through deploy/tracker)")
           .Path("path", &Options::path, "recording file (relative: from the profile's folder)")
           .String("format", &Options::format, {"auto", "hr2i", "utkinect"},
                   "the recording's format (auto: UTKinect's joints_sSS_eEE.txt by its name, else "
                   "a Kinect v2 CSV of hr2i)")
           .Path("scenario", &Options::scenario, "scenario file (source sim)")
           .Path("truth", &Options::truth,
                 "write the ground truth here as JSON at the end (source sim; empty: do not)")
           .Bool("render_person", &Options::render_person,
                 "draw the person into the depth images (source sim)")
           .Double("depth_rate_hz", &Options::depth_rate_hz, 0.1, 30.0, "Hz",
                   "depth frames per second (source sim)")
           .Double("rate_hz", &Options::rate_hz, 0.1, 1000.0, "Hz", "frame rate of the stream")
           .Bool("loop", &Options::loop, "play the recording again at its end")
           .Double("max_gap_ms", &Options::max_gap_ms, 1.0, 600000.0, "ms",
                   "source external: no interpolation across a longer pause of the tracker")
           .Double("lost_after_ms", &Options::lost_after_ms, 10.0, 600000.0, "ms",
                   "source external: no tracker frame for this long is a sensor lost")
           .String("microphone", &Options::microphone, {},
                   "source external: the sound server's source to listen to (default: its "
                   "default; empty: none)")
           .Double("voice_start_db", &Options::voice_start_db, 3.0, 40.0, "dB",
                   "microphone: a frame this far above the noise floor is voice")
           .Double("voice_hangover_ms", &Options::voice_hangover_ms, 60.0, 2000.0, "ms",
                   "microphone: an utterance ends after this long without voice");
  return *s;
}
}  // namespace

graph::Contract DepthIngest::GetContract() {
  return graph::ContractBuilder("depth_ingest", "sensor side: bodies and depth images at 30 Hz")
      .InOptional(kQuestions)
      .InOptional(kCommands)
      .InOptional(kStatus)
      .InOptional(kDecisions)
      .InOptional(kTrackerBody)
      .InOptional(kTrackerDepth)
      .Out(kBody)
      .Out(kDepth)
      .Out(kAudio)
      .Out(kTruth)
      .Options(Spec())
      .Build();
}

DepthIngest::DepthIngest(const graph::Params& p) : DepthIngest(Spec().From(p)) {}

DepthIngest::DepthIngest(const Options& o)
    : source_(o.source),
      path_(o.path),
      scenario_path_(o.scenario),
      truth_path_(o.truth),
      render_person_(o.render_person),
      rate_hz_(o.rate_hz),
      depth_rate_hz_(o.depth_rate_hz),
      loop_(o.loop),
      format_(o.format),
      lost_after_ns_(static_cast<int64_t>(o.lost_after_ms * 1e6)),
      mic_device_(o.microphone) {
  vad_options_.start_db = o.voice_start_db;
  vad_options_.hangover_ms = o.voice_hangover_ms;
  if (source_ == "external")
    resampler_ =
        std::make_unique<ingest::BodyResampler>(rate_hz_, static_cast<int64_t>(o.max_gap_ms * 1e6));
}

namespace {
constexpr int kW = 512, kH = 424;
const seg::Intrinsics kKinect{365.0f, 365.0f, 256.0f, 212.0f};  // Kinect v2 depth camera, nominal
constexpr double kTailS = 3.0;  // the stream goes on this long after the user's last gesture

msg::GestureKind KindOf(sim::Action a) {
  switch (a) {
    case sim::Action::kWave:
      return msg::GestureKind::Wave;
    case sim::Action::kNod:
      return msg::GestureKind::Nod;
    case sim::Action::kShake:
      return msg::GestureKind::Negate;
    case sim::Action::kPoint:
      return msg::GestureKind::PointAt;
  }
  return msg::GestureKind::Wave;
}

}  // namespace

Status DepthIngest::Open(graph::Context& ctx) {
  t0_ = ctx.NowNs();
  if (source_ == "sim") return OpenSim(ctx);
  if (source_ == "external") {
    // Waits for the tracker; the watch says when it is silent (from the start, too).
    last_frame_ns_ = t0_;
    next_watch_ = t0_ + lost_after_ns_;
    ctx.ScheduleAt(next_watch_);
    if (!mic_device_.empty()) {
      DEIXIS_RETURN_IF_ERROR(speech::OpenMicrophone(mic_device_ == "default" ? "" : mic_device_,
                                                    vad_options_.rate, &mic_));
      vad_ = std::make_unique<speech::VoiceActivity>(vad_options_);
      next_poll_ = t0_ + 20'000'000;
      ctx.ScheduleAt(next_poll_);
    }
    return OkStatus();
  }
  DEIXIS_RETURN_IF_ERROR(OpenRecording());
  ctx.ScheduleAt(t0_);
  return OkStatus();
}

Status DepthIngest::OpenRecording() {
  if (path_.empty()) return InvalidArgument("source `recording` needs `path`");
  const std::string name = std::filesystem::path(path_).filename().string();
  const bool utkinect =
      format_ == "utkinect" || (format_ == "auto" && name.rfind("joints_s", 0) == 0);
  if (!utkinect) return ingest::ReadHr2iRecording(path_, &rec_);
  int first_frame = 0;  // UTKinect's rows at 7-15 Hz, read onto every frame number: 30 Hz
  return ingest::ReadUtKinectJoints(path_, &rec_, &first_frame);
}

Status DepthIngest::OpenSim(graph::Context& ctx) {
  if (scenario_path_.empty()) return InvalidArgument("source `sim` needs `scenario`");
  // One run at a time writes beside this ground truth (and the speech files in the same folder).
  if (!truth_path_.empty())
    DEIXIS_RETURN_IF_ERROR(graph::FileLock::Acquire(truth_path_ + ".lock", &out_lock_));
  DEIXIS_RETURN_IF_ERROR(sim::ReadScenario(scenario_path_, &scenario_));
  body_ = std::make_unique<sim::BodySim>(scenario_.person, scenario_.screenplay, scenario_.seed,
                                         scenario_.style);
  for (const auto& g : body_->gestures()) performed_.push_back({g});
  user_ = std::make_unique<sim::SimUser>(scenario_.user, scenario_.ObjectPositions(),
                                         scenario_.after_done, scenario_.LastScriptedEnd(),
                                         scenario_.seed * 31 + 7);
  user_->SetMeant(scenario_.meant_object);
  if (scenario_.user.answers == sim::AnswerBy::kVoice) {
    // The user's voice: espeak-ng at their pitch and pace, 16 kHz as a microphone would give it.
    for (auto [text, out] : {std::pair{"yes", &voice_yes_}, std::pair{"no", &voice_no_}}) {
      speech::Audio a;
      DEIXIS_RETURN_IF_ERROR(
          speech::Synthesize(text, scenario_.voice_wpm, scenario_.voice_pitch, &a));
      out->rate = 16000;
      out->samples = speech::Resample(a.samples, a.rate, 16000);
    }
  }
  scene_ = seg::RenderBoxes(kW, kH, kKinect, scenario_.sensor_height_m, scenario_.Boxes(), 0,
                            scenario_.Cylinders());
  noisy_.resize(scene_.size());
  noise_state_ ^= scenario_.seed * 0x2545F4914F6CDD1Dull;
  ctx.ScheduleAt(t0_);
  return OkStatus();
}

Status DepthIngest::Process(graph::Context& ctx) {
  if (resampler_ != nullptr) {
    if (const msg::BodyFrame* b = ctx.Get(kTrackerBody)) return OnTrackerBody(ctx, *b);
    if (const msg::DepthFrame* d = ctx.Get(kTrackerDepth)) return OnTrackerDepth(ctx, *d);
    // The robot speaking: its own voice must not be taken for an answer (half duplex). The
    // microphone is deaf from the Say for as long as the NAO takes to say it (0.3 s + 0.06 s a
    // character, SimRobot's estimate) and 0.3 s more.
    if (const msg::RobotCommand* c = ctx.Get(kCommands);
        c != nullptr && vad_ != nullptr && c->action() == msg::RobotAction::Say) {
      const size_t chars = c->text() ? c->text()->size() : 0;
      const int64_t now = ctx.NowNs();
      if (deaf_until_ <= now) deaf_from_ = now;
      deaf_until_ = std::max(deaf_until_, now) + static_cast<int64_t>((0.6 + 0.06 * chars) * 1e9);
    }
    return OkStatus();
  }
  if (user_ == nullptr) return OkStatus();  // a recording does not listen
  const double now = Seconds(ctx.NowNs());
  if (const msg::Question* q = ctx.Get(kQuestions)) {
    const Eigen::Vector3f about =
        q->about() ? Eigen::Vector3f(q->about()->x(), q->about()->y(), q->about()->z())
                   : Eigen::Vector3f::Zero();
    user_->OnQuestion(q->id(), about, q->text() ? q->text()->str() : "", now);
  } else if (const msg::RobotCommand* c = ctx.Get(kCommands)) {
    user_->OnCommand(c->id(), c->action() == msg::RobotAction::Say,
                     c->text() ? c->text()->str() : "", now);
  } else if (const msg::RobotStatus* s = ctx.Get(kStatus)) {
    if (s->state() == msg::RobotState::Completed || s->state() == msg::RobotState::Refused ||
        s->state() == msg::RobotState::Failed)
      user_->OnCommandFinished(s->command_id(), now);
  } else if (ctx.Get(kDecisions) != nullptr) {
    user_->OnDecision(now);
  }
  return OkStatus();
}

Status DepthIngest::OnTimer(graph::Context& ctx) {
  const int64_t now = ctx.NowNs();
  if (resampler_ != nullptr) {
    if (vad_ != nullptr && now >= next_poll_) {
      PollMicrophone(ctx, now);
      next_poll_ = now + 20'000'000;
      ctx.ScheduleAt(next_poll_);
    }
    if (now >= next_watch_) return WatchTracker(ctx, now);
    return OkStatus();
  }
  if (body_ != nullptr) {
    DEIXIS_RETURN_IF_ERROR(TickSim(ctx, now));
  } else {
    if (next_ >= rec_.frames.size()) {
      if (!loop_) return EndOfStream();
      next_ = 0;
    }
    EmitBody(ctx, rec_.frames[next_++], now);
  }
  ++frame_index_;
  // Frames on a fixed grid from the first one, so a late timer does not shift the stream.
  ctx.ScheduleAt(t0_ + static_cast<int64_t>(std::llround(frame_index_ * 1e9 / rate_hz_)));
  return OkStatus();
}

Status DepthIngest::TickSim(graph::Context& ctx, int64_t now) {
  const double t = frame_index_ / rate_hz_;
  if (frame_index_ == 0) EmitTruthScene(ctx, now);
  // What the user starts now: answers (gestures or words) and the rest of the screenplay.
  for (const sim::Reaction& r : user_->Due(t)) {
    if (r.kind == sim::Reaction::Kind::kGesture) {
      performed_.push_back({body_->Add(r.gesture), r.answer_to, r.yes});
      user_->BusyUntil(performed_.back().g.start_s + performed_.back().g.duration_s);
    } else {
      const auto& v = r.yes ? voice_yes_ : voice_no_;
      const double len = static_cast<double>(v.samples.size()) / std::max(1, v.rate);
      utterances_.push_back({r.at_s, r.at_s + len, r.yes, r.answer_to});
      user_->BusyUntil(r.at_s + len);
    }
  }
  // The stream ends when the user has nothing more to do, a little after their last gesture.
  double last_end = 0;
  for (const auto& p : performed_) last_end = std::max(last_end, p.g.start_s + p.g.duration_s);
  for (const auto& u : utterances_) last_end = std::max(last_end, u.end_s);
  const auto quiet = user_->QuietAfter();
  if (t > scenario_.duration_s || (quiet && t > std::max(last_end, *quiet) + kTailS))
    return EndOfStream();

  const ingest::BodySample sample = body_->At(t);
  const int every = std::max(1, static_cast<int>(std::lround(rate_hz_ / depth_rate_hz_)));
  if (frame_index_ % every == 0) EmitDepth(ctx, now);
  EmitBody(ctx, sample, now);
  for (auto& p : performed_)
    if (!p.published && p.g.start_s + p.g.duration_s <= t) {
      EmitTruthGesture(ctx, p, now);
      p.published = true;
    }
  for (auto& u : utterances_)
    if (!u.sent && u.end_s <= t) EmitUtterance(ctx, u, now);
  return OkStatus();
}

// Kinect v2 depth noise: about 1.5 mm at 1 m, growing with the square of the distance; seeded by
// the scenario. The person is drawn over the static scene (floor and objects) first.
void DepthIngest::EmitDepth(graph::Context& ctx, int64_t now) {
  noisy_ = scene_;
  if (render_person_)
    sim::RenderBody(body_->true_joints(), body_->height(), kKinect, kW, kH, &noisy_);
  seg::AddKinectV2Noise(&noisy_, &noise_state_);
  auto& fbb = ctx.builder(kDepth);
  auto data = fbb.CreateVector(noisy_);
  const msg::Intrinsics k(kKinect.fx, kKinect.fy, kKinect.cx, kKinect.cy);
  auto hdr = ctx.MakeHeader(kDepth, now);
  ctx.Emit(kDepth, msg::CreateDepthFrame(fbb, hdr, frame_index_, kW, kH, &k, data));
}

// A tracker's body: resampled onto rate_hz by its sensor time, each grid frame published now
// (the header's origin stays the tracker's, so latency is measured from its publish).
Status DepthIngest::OnTrackerBody(graph::Context& ctx, const msg::BodyFrame& b) {
  const int64_t now = ctx.NowNs();
  if (lost_)
    ctx.Report(msg::Severity::Info,
               fmt::format("sensor back: a tracker frame after {:.0f} ms without",
                           (now - last_frame_ns_) / 1e6));
  lost_ = false;
  seen_ = true;
  last_frame_ns_ = now;
  const int64_t t =
      b.sensor_time_ns() >= 0 ? b.sensor_time_ns() : (b.header() ? b.header()->stamp_ns() : now);
  ingest::BodySample s;
  s.skeleton = kinect::SkeletonFromMessage(b);
  // What crossed a process boundary is checked again: a non-finite or absurd joint is not seen.
  for (int j = 0; j < kinect::kJointCount; ++j)
    if (!kinect::Measurable(s.skeleton.joint[j])) {
      s.skeleton.joint[j].setConstant(std::numeric_limits<float>::quiet_NaN());
      s.skeleton.tracking[j] = kinect::Tracking::kNotTracked;
    }
  s.face = kinect::FaceFromMessage(b);
  if (s.face.tracked &&
      !(std::isfinite(s.face.pitch) && std::isfinite(s.face.yaw) && std::isfinite(s.face.roll)))
    s.face = {};
  s.body_id = b.body_id();
  resampled_.clear();
  switch (resampler_->Add(t, s, &resampled_)) {
    case ingest::BodyResampler::Fed::kBackwards:
      return InvalidArgument(fmt::format(
          "tracker frame {} goes back in time (sensor time {} ns): dropped", b.frame_index(), t));
    case ingest::BodyResampler::Fed::kRepeated:
      return OkStatus();  // the same time as the frame before, already given
    case ingest::BodyResampler::Fed::kRestarted:
    case ingest::BodyResampler::Fed::kOk:
      break;
  }
  for (const auto& f : resampled_) {
    EmitBody(ctx, f, now);
    ++frame_index_;
  }
  return OkStatus();
}

Status DepthIngest::OnTrackerDepth(graph::Context& ctx, const msg::DepthFrame& d) {
  const size_t n = static_cast<size_t>(d.width()) * d.height();
  const msg::Intrinsics* k = d.intrinsics();
  if (n == 0 || d.depth_mm() == nullptr || d.depth_mm()->size() != n)
    return InvalidArgument(fmt::format("tracker depth image {}: {}x{} with {} values: dropped",
                                       d.frame_index(), d.width(), d.height(),
                                       d.depth_mm() ? d.depth_mm()->size() : 0));
  if (k == nullptr || !(k->fx() > 0 && k->fy() > 0 && std::isfinite(k->fx()) &&
                        std::isfinite(k->fy()) && std::isfinite(k->cx()) && std::isfinite(k->cy())))
    return InvalidArgument(fmt::format(
        "tracker depth image {}: no usable intrinsics (focal lengths positive and finite): dropped",
        d.frame_index()));
  auto& fbb = ctx.builder(kDepth);
  auto data = fbb.CreateVector(d.depth_mm()->data(), n);
  auto hdr = ctx.MakeHeader(kDepth, ctx.NowNs());
  ctx.Emit(kDepth, msg::CreateDepthFrame(fbb, hdr, depth_index_++, d.width(), d.height(), k, data));
  return OkStatus();
}

// Says once when the tracker falls silent for lost_after_ms (or never started), then checks on.
Status DepthIngest::WatchTracker(graph::Context& ctx, int64_t now) {
  const int64_t silent = now - last_frame_ns_;
  if (!lost_ && silent >= lost_after_ns_) {
    lost_ = true;
    ctx.Report(msg::Severity::Warning,
               seen_ ? fmt::format("sensor lost: no tracker frame for {:.0f} ms", silent / 1e6)
                     : fmt::format("sensor lost: no tracker frame yet, {:.0f} ms after the start",
                                   silent / 1e6));
  }
  const int64_t next = lost_ ? now + lost_after_ns_ : last_frame_ns_ + lost_after_ns_;
  next_watch_ = std::max(next, now + lost_after_ns_ / 4);
  ctx.ScheduleAt(next_watch_);
  return OkStatus();
}

// What the microphone recorded since the last poll, through the voice detector: each utterance
// ends on `audio`, stamped with the end of its voice (what came after it is still in the buffer).
void DepthIngest::PollMicrophone(graph::Context& ctx, int64_t now) {
  if (mic_ == nullptr) {
    if (now < next_reopen_) return;
    next_reopen_ = now + 1'000'000'000;
    if (!speech::OpenMicrophone(mic_device_ == "default" ? "" : mic_device_, vad_options_.rate,
                                &mic_)
             .ok())
      return;
    ctx.Report(msg::Severity::Info, fmt::format("microphone '{}' is back", mic_device_));
  }
  mic_samples_.clear();
  if (Status st = mic_->Read(&mic_samples_); !st.ok()) {
    ctx.Report(msg::Severity::Warning, st.message() + "; trying it again every second");
    mic_.reset();
    next_reopen_ = now + 1'000'000'000;
    return;
  }
  std::vector<speech::VoiceActivity::Utterance> done;
  vad_->Feed(mic_samples_.data(), mic_samples_.size(), &done);
  mic_position_ += static_cast<int64_t>(mic_samples_.size());
  for (const auto& u : done) {
    const int64_t after = mic_position_ - u.voice_end;  // samples recorded since its voice ended
    const int64_t end_ns = now - after * 1'000'000'000 / vad_options_.rate;
    const int64_t begin_ns =
        now - (mic_position_ - u.first_sample) * 1'000'000'000 / vad_options_.rate;
    if (begin_ns < deaf_until_ && end_ns > deaf_from_) continue;  // the robot's own voice
    auto& fbb = ctx.builder(kAudio);
    auto samples = fbb.CreateVector(u.samples);
    auto hdr = ctx.MakeHeader(kAudio, end_ns);
    ctx.Emit(kAudio,
             msg::CreateAudioFrame(fbb, hdr, static_cast<uint32_t>(vad_options_.rate), samples));
  }
}

void DepthIngest::EmitBody(graph::Context& ctx, const ingest::BodySample& s, int64_t now) {
  auto& fbb = ctx.builder(kBody);
  auto hdr = ctx.MakeHeader(kBody, now);
  ctx.Emit(kBody,
           kinect::BodyFrameToMessage(fbb, hdr, frame_index_, s.body_id, s.skeleton, s.face));
}

void DepthIngest::EmitTruthScene(graph::Context& ctx, int64_t now) {
  auto& fbb = ctx.builder(kTruth);
  std::vector<msg::TruthObject> objs;
  for (const auto& o : scenario_.objects)
    objs.emplace_back(msg::Vec3(o.x, -scenario_.sensor_height_m, o.z),
                      static_cast<uint8_t>(o.kind == "box"));
  auto ov = fbb.CreateVectorOfStructs(objs);
  auto hdr = ctx.MakeHeader(kTruth, now);
  ctx.Emit(kTruth, msg::CreateTruthEvent(fbb, hdr, msg::TruthKind::Scene, msg::GestureKind::Wave,
                                         msg::Arm::None, now, now, 0, scenario_.meant_object, ov));
}

void DepthIngest::EmitTruthGesture(graph::Context& ctx, const Performed& p, int64_t now) {
  auto& fbb = ctx.builder(kTruth);
  auto hdr = ctx.MakeHeader(kTruth, now);
  const msg::Arm arm = p.g.action == sim::Action::kWave || p.g.action == sim::Action::kPoint
                           ? (p.g.arm == sim::Side::kLeft ? msg::Arm::Left : msg::Arm::Right)
                           : msg::Arm::None;
  ctx.Emit(kTruth, msg::CreateTruthEvent(fbb, hdr, msg::TruthKind::Gesture, KindOf(p.g.action), arm,
                                         Ns(p.g.start_s), Ns(p.g.start_s + p.g.duration_s),
                                         p.answer_to, user_->meant()));
}

void DepthIngest::EmitUtterance(graph::Context& ctx, Utterance& u, int64_t now) {
  u.sent = true;
  const auto& v = u.yes ? voice_yes_ : voice_no_;
  {  // The truth first: whoever scores the answer sees what was said before what was heard.
    auto& fbb = ctx.builder(kTruth);
    auto text = fbb.CreateString(u.yes ? "yes" : "no");
    auto hdr = ctx.MakeHeader(kTruth, now);
    ctx.Emit(kTruth, msg::CreateTruthEvent(fbb, hdr, msg::TruthKind::Voice, msg::GestureKind::Wave,
                                           msg::Arm::None, Ns(u.begin_s), Ns(u.end_s), u.answer_to,
                                           user_->meant(), 0, text));
  }
  // The room: background noise 30 dB below the voice's peak, a new draw for every utterance.
  int peak = 1;
  for (int16_t x : v.samples) peak = std::max(peak, std::abs(static_cast<int>(x)));
  const float sd = peak * 0.0316f / 3;
  std::vector<int16_t> pcm(v.samples.size());
  for (size_t i = 0; i < pcm.size(); ++i)
    pcm[i] = static_cast<int16_t>(
        std::clamp(v.samples[i] + seg::NearNormal(&noise_state_) * sd, -32768.0f, 32767.0f));
  auto& fbb = ctx.builder(kAudio);
  auto samples = fbb.CreateVector(pcm);
  auto hdr = ctx.MakeHeader(kAudio, Ns(u.begin_s));
  ctx.Emit(kAudio, msg::CreateAudioFrame(fbb, hdr, static_cast<uint32_t>(v.rate), samples));
}

// The ground truth beside the run: the scene, the object meant, and every gesture and utterance
// with its labelled interval (seconds from the start of the stream).
Status DepthIngest::Close(graph::Context&) {
  if (body_ == nullptr || truth_path_.empty()) return OkStatus();
  nlohmann::json j;
  j["scenario"] = scenario_path_;
  j["seed"] = scenario_.seed;
  j["sensor_height_m"] = scenario_.sensor_height_m;
  j["person"] = {
      {"height_m", scenario_.person.height_m},
      {"feet", {scenario_.person.feet.x(), scenario_.person.feet.y(), scenario_.person.feet.z()}}};
  j["objects"] = nlohmann::json::array();
  for (const auto& o : scenario_.objects)
    j["objects"].push_back(
        {{"kind", o.kind}, {"position", {o.x, -scenario_.sensor_height_m, o.z}}});
  j["meant_object"] = user_->meant();
  j["gestures"] = nlohmann::json::array();
  for (const auto& p : performed_) {
    nlohmann::json g{{"gesture", msg::EnumNameGestureKind(KindOf(p.g.action))},
                     {"begin_s", p.g.start_s},
                     {"end_s", p.g.start_s + p.g.duration_s},
                     {"performed", p.published}};
    if (p.g.action == sim::Action::kWave || p.g.action == sim::Action::kPoint)
      g["arm"] = p.g.arm == sim::Side::kLeft ? "left" : "right";
    if (p.answer_to) g["answers_question"] = p.answer_to;
    j["gestures"].push_back(g);
  }
  j["utterances"] = nlohmann::json::array();
  for (const auto& u : utterances_)
    j["utterances"].push_back({{"text", u.yes ? "yes" : "no"},
                               {"begin_s", u.begin_s},
                               {"end_s", u.end_s},
                               {"answers_question", u.answer_to},
                               {"performed", u.sent}});
  std::error_code ec;
  if (auto dir = std::filesystem::path(truth_path_).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir, ec);
  std::ofstream f(truth_path_);
  if (!f) return Internal(fmt::format("{}: cannot write the ground truth", truth_path_));
  f << j.dump(2) << "\n";
  return f ? OkStatus() : Internal(fmt::format("{}: cannot write the ground truth", truth_path_));
}

DEIXIS_REGISTER_OPERATOR(DepthIngest);

}  // namespace deixis::ops
