// The shipped graph on a real recording, on the virtual clock: the gestures it announces, in
// order, for HuPBA sequence 10 (whose labels are: point_at 292-468, negate 588-655, nod 693-789,
// wave 815-882, 1-based). Derived figures only; the recording is read from ../shared/data.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <fstream>
#include <iterator>

#include "graph/file_lock.h"
#include "graph/mcap.h"
#include "graph/replay.h"
#include "tests/graph/test_util.h"
#include "tests/operators/data_dir.h"

namespace deixis::testing {
namespace {

// A capture whose channel metadata has a start_ns that is not a number aborted replay in stoll.
TEST(Replay, ACaptureWithANonNumericStartIsAClearError) {
  const std::string path = WriteTemp("bad_start.mcap", "");
  {
    std::unique_ptr<mcap::Writer> w;
    ASSERT_TRUE(mcap::Writer::Open(path, "sim", &w).ok());
    const uint16_t s = w->AddSchema("deixis.msg.BodyFrame", "flatbuffer", {1, 2, 3});
    w->AddChannel(s, "body", "flatbuffer", {{"type", "BodyFrame"}, {"start_ns", "12abc"}});
    ASSERT_TRUE(w->Close().ok());
  }
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(std::string(DEIXIS_SOURCE_DIR) + "/profiles/sim.yaml",
                                 graph::Registry::Global(), &spec, &errors));
  graph::ReplayResult result;
  Status st = graph::Replay(path, spec, graph::Registry::Global(), {}, &result);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("channel 'body' has start_ns '12abc', not a time in nanoseconds"),
            std::string::npos)
      << st.message();
}

// Two runs writing into one output folder: the second is refused at start, naming the first; once
// the first is done the folder is free again. And a simulated run holds it (two `--fast` runs of
// sim.yaml at once wrote the same ground truth and speech files).
TEST(OutputLock, ASecondWriterOfTheSameFolderIsRefusedWhileTheFirstHoldsIt) {
  const std::string path = WriteTemp("out_lock/ground_truth.json", "") + ".lock";
  std::unique_ptr<graph::FileLock> first, second;
  ASSERT_TRUE(graph::FileLock::Acquire(path, &first).ok());
  const Status st = graph::FileLock::Acquire(path, &second);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find(fmt::format("another run (pid {}) is writing beside it", ::getpid())),
            std::string::npos)
      << st.message();
  first.reset();
  EXPECT_TRUE(graph::FileLock::Acquire(path, &second).ok());
}

TEST(Pipeline, RecordingProfileAnnouncesTheGesturesOfHupbaSequence10InOrder) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_hupba");
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(std::string(DEIXIS_SOURCE_DIR) + "/profiles/recording.yaml",
                                 graph::Registry::Global(), &spec, &errors));
  TestRun run(spec);
  struct Ev {
    msg::GestureKind kind;
    uint32_t begin, end;
  };
  std::vector<Ev> events;
  ASSERT_TRUE(run.exec
                  ->Tap("gestures",
                        [&](const graph::MessagePtr& m) {
                          auto* g = m->As<msg::GestureEvent>();
                          events.push_back({g->gesture(), g->begin_frame(), g->end_frame()});
                        })
                  .ok());
  graph::RunReport r = run.Run();
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].kind, msg::GestureKind::Negate);
  EXPECT_EQ(events[1].kind, msg::GestureKind::Nod);
  EXPECT_EQ(events[2].kind, msg::GestureKind::Wave);
  // Each is announced (its `end` is the frame it was recognised at) before its labelled interval
  // is over and not more than 2 s (60 frames) before it begins: the head shake here starts about
  // 45 frames before its annotated start (0-based labels).
  const std::pair<uint32_t, uint32_t> labels[3] = {{587, 654}, {692, 788}, {814, 881}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(events[k].end, labels[k].second) << k;
    EXPECT_GE(events[k].end + 60, labels[k].first) << k;
  }
  EXPECT_EQ(r.period_misses + r.budget_misses, 0u);
  EXPECT_EQ(FindTopic(r, "body")->messages, 1036u);
}

}  // namespace
}  // namespace deixis::testing

namespace deixis::testing {
namespace {

// The main job on the virtual clock: the simulated user of profiles/scenarios/default.yaml waves,
// points at the cookie box among two bottles, is asked "is it the biggest one?", nods; the robot
// shows the cookie box. (The recognisers run with the parameters trained on the real recordings.)
TEST(Pipeline, TheSimulatedUserTestEndsWithTheCookieBoxShown) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");  // the gesture models are rebuilt from it
  // sim.yaml as shipped, but writing no ground truth or speech into the checkout's out/ folder:
  // a run of sim.yaml there holds that folder (OutputLock), and the suite's other runs of it (the
  // CLI test's) would otherwise refuse this one, or this one them, when ctest runs them at once.
  const std::string profile = WriteTemp(
      "cookie.yaml",
      fmt::format("extends: {}/profiles/sim.yaml\nname: cookie\noperators:\n  ingest:\n    "
                  "params:\n      truth: \"\"\n  actuation:\n    params:\n      speech_out: none\n",
                  DEIXIS_SOURCE_DIR));
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(profile, graph::Registry::Global(), &spec, &errors))
      << errors[0].ToString();
  TestRun run(spec);
  std::vector<std::pair<msg::DecisionOutcome, Eigen::Vector3f>> decisions;
  std::vector<msg::RobotAction> actions;
  std::vector<std::string> questions;
  ASSERT_TRUE(
      run.exec
          ->Tap("dialogue.decisions",
                [&](const graph::MessagePtr& m) {
                  auto* d = m->As<msg::Decision>();
                  decisions.push_back(
                      {d->outcome(), {d->object()->x(), d->object()->y(), d->object()->z()}});
                })
          .ok());
  ASSERT_TRUE(run.exec
                  ->Tap("robot.commands",
                        [&](const graph::MessagePtr& m) {
                          actions.push_back(m->As<msg::RobotCommand>()->action());
                        })
                  .ok());
  ASSERT_TRUE(run.exec
                  ->Tap("dialogue.questions",
                        [&](const graph::MessagePtr& m) {
                          questions.push_back(m->As<msg::Question>()->text()->str());
                        })
                  .ok());
  graph::RunReport r = run.Run();
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_EQ(decisions[0].first, msg::DecisionOutcome::Chosen);
  EXPECT_NEAR(decisions[0].second.x(), 0.35f, 0.06f);  // the cookie box, not a bottle
  EXPECT_NEAR(decisions[0].second.z(), 3.05f, 0.1f);
  ASSERT_EQ(questions.size(), 1u);
  EXPECT_EQ(questions[0], "Is it the biggest one?");
  EXPECT_EQ(actions.front(), msg::RobotAction::WaveBack);
  EXPECT_NE(std::find(actions.begin(), actions.end(), msg::RobotAction::ShowObject), actions.end());
  EXPECT_EQ(r.period_misses, 0u);
}

}  // namespace
}  // namespace deixis::testing

namespace deixis::testing {
namespace {

uint64_t Fnv(uint64_t h, const uint8_t* p, size_t n) {
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

struct SimFrames {
  uint64_t body = 14695981039346656037ull, depth = 14695981039346656037ull;
  size_t depth_frames = 0;
  std::vector<uint16_t> first_depth;
};

SimFrames PlaySim(const std::string& scenario, bool render_person) {
  const std::string yaml = fmt::format(
      "name: simonly\nhosts: {{local: {{address: 127.0.0.1}}}}\nprocesses: {{main: {{host: "
      "local}}}}\n"
      "placement: {{default: main}}\noperators:\n  ingest:\n    type: depth_ingest\n"
      "    params: {{source: sim, scenario: {}, render_person: {}}}\n"
      "    outputs: {{body: body, depth: depth, audio: audio, truth: truth}}\n",
      scenario, render_person ? "true" : "false");
  graph::GraphSpec spec = LoadText(yaml, "simonly.yaml");
  TestRun run(spec);
  SimFrames f;
  EXPECT_TRUE(
      run.exec
          ->Tap("body",
                [&](const graph::MessagePtr& m) { f.body = Fnv(f.body, m->data(), m->size()); })
          .ok());
  EXPECT_TRUE(run.exec
                  ->Tap("depth",
                        [&](const graph::MessagePtr& m) {
                          f.depth = Fnv(f.depth, m->data(), m->size());
                          if (f.depth_frames++ == 0) {
                            const auto* d = m->As<msg::DepthFrame>();
                            f.first_depth.assign(d->depth_mm()->begin(), d->depth_mm()->end());
                          }
                        })
                  .ok());
  run.Run();
  return f;
}

std::string ScenarioWithSeed(int seed, const std::string& answers = "gesture") {
  std::ifstream in(std::string(DEIXIS_SOURCE_DIR) + "/profiles/scenarios/default.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("seed: 1"), 7, fmt::format("seed: {}", seed));
  text.replace(text.find("answers: gesture"), 16, "answers: " + answers);
  text.replace(text.find("duration_s: 90"), 14, "duration_s: 12");
  return WriteTemp(fmt::format("scenario-{}-{}.yaml", seed, answers), text);
}

TEST(SimSource, TheSameSeedGivesTheSameFramesAndThePersonIsInTheDepthImages) {
  const SimFrames a = PlaySim(ScenarioWithSeed(1), true), b = PlaySim(ScenarioWithSeed(1), true),
                  c = PlaySim(ScenarioWithSeed(2), true),
                  bare = PlaySim(ScenarioWithSeed(1), false);
  EXPECT_GT(a.depth_frames, 50u);  // 12 s at 5 Hz
  EXPECT_EQ(a.body, b.body);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.body, c.body);
  EXPECT_NE(a.depth, c.depth);
  // Against the scene without the person: the pixels where something stands 15 cm or more in
  // front of what is behind it (beyond the depth noise) are the person's, a few thousand at 2.4 m.
  ASSERT_EQ(a.first_depth.size(), bare.first_depth.size());
  size_t nearer = 0;
  for (size_t i = 0; i < a.first_depth.size(); ++i)
    nearer += a.first_depth[i] != 0 &&
              (bare.first_depth[i] == 0 || a.first_depth[i] + 150 < bare.first_depth[i]);
  EXPECT_GT(nearer, 3000u);
  EXPECT_LT(nearer, 30000u);
}

// speech_input hears "yes" and "no"; an empty utterance and one at 1 Hz are Unknown answers (the
// second also a health event), and nothing else is lost.
TEST(SpeechInput, HearsYesAndNoAndSurvivesUtterancesNoMicrophoneGives) {
  graph::GraphSpec spec = LoadText(
      "name: speech\nhosts: {local: {address: 127.0.0.1}}\nprocesses: {main: {host: local}}\n"
      "placement: {default: main}\noperators:\n  mic:\n    type: test_audio\n    outputs: {audio: "
      "audio}\n"
      "  speech:\n    type: speech_input\n    inputs: {audio: audio}\n    outputs: {answers: "
      "answers}\n",
      "speech.yaml");
  TestRun run(spec);
  std::vector<msg::AnswerValue> answers;
  std::vector<std::string> health;
  ASSERT_TRUE(run.exec
                  ->Tap("answers",
                        [&](const graph::MessagePtr& m) {
                          answers.push_back(m->As<msg::Answer>()->value());
                        })
                  .ok());
  ASSERT_TRUE(run.exec
                  ->Tap("health.events",
                        [&](const graph::MessagePtr& m) {
                          health.push_back(m->As<msg::HealthEvent>()->what()->str());
                        })
                  .ok());
  graph::RunReport r = run.Run();
  ASSERT_EQ(answers.size(), 4u);
  EXPECT_EQ(answers[0], msg::AnswerValue::Yes);
  EXPECT_EQ(answers[1], msg::AnswerValue::Unknown);
  EXPECT_EQ(answers[2], msg::AnswerValue::Unknown);
  EXPECT_EQ(answers[3], msg::AnswerValue::No);
  ASSERT_EQ(health.size(), 1u);
  EXPECT_NE(health[0].find("at 1 Hz"), std::string::npos) << health[0];
}

// A user who answers by voice: espeak-ng speaks "yes", pocketsphinx hears it, the dialogue takes
// it.
TEST(Pipeline, AVoicedYesAnswersTheRobotsQuestion) {
  DEIXIS_REQUIRE_DATA(dir, "hr2i_extras");
  std::string scen = ScenarioWithSeed(1, "voice");
  {
    std::ifstream in(scen);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("duration_s: 12"), 14, "duration_s: 90");
    std::ofstream(scen) << text;
  }
  const std::string profile = WriteTemp(
      "voice.yaml",
      fmt::format("extends: {}/profiles/sim.yaml\nname: voice\noperators:\n  ingest:\n    params:\n"
                  "      scenario: {}\n      truth: \"\"\n  actuation:\n    params:\n      "
                  "speech_out: none\n",
                  DEIXIS_SOURCE_DIR, scen));
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile(profile, graph::Registry::Global(), &spec, &errors))
      << errors[0].ToString();
  TestRun run(spec);
  std::vector<msg::AnswerValue> answers;
  std::vector<std::pair<msg::DecisionOutcome, float>> decisions;
  ASSERT_TRUE(run.exec
                  ->Tap("dialogue.answers",
                        [&](const graph::MessagePtr& m) {
                          answers.push_back(m->As<msg::Answer>()->value());
                        })
                  .ok());
  ASSERT_TRUE(run.exec
                  ->Tap("dialogue.decisions",
                        [&](const graph::MessagePtr& m) {
                          auto* d = m->As<msg::Decision>();
                          decisions.push_back({d->outcome(), d->object()->x()});
                        })
                  .ok());
  run.Run();
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0], msg::AnswerValue::Yes);  // "is it the biggest one?" - the box, yes
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_EQ(decisions[0].first, msg::DecisionOutcome::Chosen);
  EXPECT_NEAR(decisions[0].second, 0.35f, 0.06f);
}

}  // namespace
}  // namespace deixis::testing
