// depth_ingest: the sensor side. Plays a recording, or the simulated world, as a live 30 Hz stream.
//
// Sources: `recording` plays a Kinect v2 skeleton CSV of ../shared/data (hr2i_hupba, hr2i_extras)
// with its face file at `rate_hz`, stamping each frame with the clock (so downstream latencies are
// measured from the moment a frame "arrives"); these recordings have no depth images, so `depth`
// stays silent with them. `sim` plays a scenario (profiles/scenarios): the simulated person
// (sim_body.h) at `rate_hz`, and 512x424 depth frames of the floor, the objects and the person
// (sim_render.h) at `depth_rate_hz`, with Kinect v2 intrinsics and depth noise growing with the
// square of the distance. The simulated user reacts to the robot (sim_user.h): it hears the
// questions (optional inputs, wired in profiles/sim.yaml), answers them with a nod, a head shake
// or by voice (an espeak-ng utterance on `audio`), and goes on with its screenplay when the robot
// is done. What the user did and meant is published on `truth` and written to the `truth` file.
// `external` waits for a body tracker outside deixis, fed through the tracker bridge
// (deploy/tracker/deixis_tracker.h, docs/tracker.md) on the topics wired to `tracker_body` and
// `tracker_depth`: its bodies resampled onto `rate_hz` by the tracker's own time stamps
// (body_resampler.h), its depth images checked and passed on; no frame for `lost_after_ms` is a
// "sensor lost" health event (and its return another). With `microphone` (a sound server's source,
// "default" for its default), the sensor side also listens: utterances cut by an energy detector
// (operators/speech/voice_activity.h) go out on `audio`, stamped with the end of the voice; a
// missing device is an error at start, one that goes away a health event (and it is tried again
// every second). While the robot says something (a Say on `commands`), what the microphone hears
// is its own voice, not an answer: dropped.
//
// Inputs (all optional; only the simulated user listens)
//   questions  Question      the robot's questions
//   commands   RobotCommand  what the robot was told (the user hears its Says)
//   status     RobotStatus   when the robot has finished
//   decisions  Decision      the end of the robot's task
//   tracker_body   BodyFrame   a tracker's bodies (source external), its sensor_time_ns set
//   tracker_depth  DepthFrame  a tracker's depth images (source external)
// Outputs
//   body   BodyFrame   one body per frame, joints in Kinect v2 order, face angles in degrees
//   depth  DepthFrame  512x424 depth images in millimetres (when the source has them)
//   audio  AudioFrame  the simulated user's spoken answers, one utterance each
//   truth  TruthEvent  ground truth (source sim): the scene, then each gesture and utterance
// Parameters: the fields of `Options` below, declared once with their ranges and docs in
// depth_ingest.cc (deixis describe, docs/operators.md). Profile
//   ingest:
//     type: depth_ingest
//     params: {source: recording, path: ../../shared/data/hr2i_hupba/HuPBA_seqs10.csv}
//     outputs: {body: body, depth: depth}
#pragma once

#include <memory>
#include <string>

#include "graph/file_lock.h"
#include "graph/operator.h"
#include "operators/datasets/body_resampler.h"
#include "operators/datasets/hr2i_reader.h"
#include "operators/simulator/scenario.h"
#include "operators/simulator/sim_user.h"
#include "operators/speech/microphone.h"
#include "operators/speech/speech.h"
#include "operators/speech/voice_activity.h"

namespace deixis::ops {

class DepthIngest final : public graph::Operator {
 public:
  static constexpr graph::Input<msg::Question> kQuestions{"questions",
                                                          "the robot's questions (simulated user)"};
  static constexpr graph::Input<msg::RobotCommand> kCommands{"commands",
                                                             "robot commands (simulated user)"};
  static constexpr graph::Input<msg::RobotStatus> kStatus{"status",
                                                          "robot progress (simulated user)"};
  static constexpr graph::Input<msg::Decision> kDecisions{"decisions",
                                                          "the robot's decisions (simulated user)"};
  static constexpr graph::Input<msg::BodyFrame> kTrackerBody{
      "tracker_body", "a body tracker's frames (source external)"};
  static constexpr graph::Input<msg::DepthFrame> kTrackerDepth{
      "tracker_depth", "a tracker's depth images (source external)"};
  static constexpr graph::Output<msg::BodyFrame> kBody{"body", "tracked body, one per frame"};
  static constexpr graph::Output<msg::DepthFrame> kDepth{"depth", "depth image, millimetres"};
  static constexpr graph::Output<msg::AudioFrame> kAudio{"audio", "spoken answers (source sim)"};
  static constexpr graph::Output<msg::TruthEvent> kTruth{"truth", "ground truth (source sim)"};
  struct Options {
    std::string source = "recording";
    std::string path;
    std::string scenario;
    std::string truth;
    bool render_person = true;
    double depth_rate_hz = 5.0;
    double rate_hz = 30.0;
    bool loop = false;
    std::string format = "auto";
    double max_gap_ms = 1000.0;
    double lost_after_ms = 500.0;
    std::string microphone;  // source external: a sound server's source ("default"), or none
    double voice_start_db = 12.0;
    double voice_hangover_ms = 200.0;
  };
  static graph::Contract GetContract();

  explicit DepthIngest(const graph::Params& p);
  explicit DepthIngest(const Options& o);
  Status Open(graph::Context& ctx) override;
  Status Process(graph::Context& ctx) override;
  Status OnTimer(graph::Context& ctx) override;
  Status Close(graph::Context& ctx) override;

 private:
  struct Utterance {
    double begin_s, end_s;
    bool yes;
    uint32_t answer_to;
    bool sent = false;
  };
  struct Performed {
    sim::Gesture g;
    uint32_t answer_to = 0;
    bool yes = false;
    bool published = false;
  };
  Status OpenSim(graph::Context& ctx);
  Status OpenRecording();
  Status OnTrackerBody(graph::Context& ctx, const msg::BodyFrame& b);
  Status OnTrackerDepth(graph::Context& ctx, const msg::DepthFrame& d);
  Status WatchTracker(graph::Context& ctx, int64_t now);
  void PollMicrophone(graph::Context& ctx, int64_t now);
  Status TickSim(graph::Context& ctx, int64_t now);
  void EmitBody(graph::Context& ctx, const ingest::BodySample& s, int64_t now);
  void EmitDepth(graph::Context& ctx, int64_t now);
  void EmitTruthScene(graph::Context& ctx, int64_t now);
  void EmitTruthGesture(graph::Context& ctx, const Performed& p, int64_t now);
  void EmitUtterance(graph::Context& ctx, Utterance& u, int64_t now);
  int64_t Ns(double s) const { return t0_ + static_cast<int64_t>(std::llround(s * 1e9)); }
  double Seconds(int64_t ns) const { return (ns - t0_) / 1e9; }

  std::string source_, path_, scenario_path_, truth_path_;
  std::unique_ptr<graph::FileLock> out_lock_;  // held while this run writes its output folder
  bool render_person_;
  double rate_hz_, depth_rate_hz_;
  sim::Scenario scenario_;
  std::unique_ptr<sim::BodySim> body_;
  std::unique_ptr<sim::SimUser> user_;
  std::vector<Performed> performed_;
  std::vector<Utterance> utterances_;
  speech::Audio voice_yes_, voice_no_;
  std::vector<uint16_t> scene_, noisy_;
  uint64_t noise_state_ = 0x9E3779B97F4A7C15ull;
  bool loop_;
  std::string format_;
  // source external
  std::unique_ptr<ingest::BodyResampler> resampler_;
  std::vector<ingest::BodySample> resampled_;
  int64_t lost_after_ns_ = 0, last_frame_ns_ = 0;
  bool lost_ = false, seen_ = false;
  uint32_t depth_index_ = 0;
  int64_t next_watch_ = 0;
  // The microphone (source external, `microphone` set): polled every 20 ms, utterances cut.
  std::string mic_device_;
  std::unique_ptr<speech::Microphone> mic_;
  std::unique_ptr<speech::VoiceActivity> vad_;
  speech::VadOptions vad_options_;
  std::vector<int16_t> mic_samples_;
  int64_t mic_position_ = 0, next_poll_ = 0, next_reopen_ = 0;
  int64_t deaf_from_ = 0, deaf_until_ = 0;  // the robot speaks: its voice is not an answer
  ingest::Recording rec_;
  size_t next_ = 0;
  uint32_t frame_index_ = 0;
  int64_t t0_ = 0;
};

}  // namespace deixis::ops
