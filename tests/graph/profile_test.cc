// Profile loading and validation: the shipped profiles load, each broken fixture fails with its
// expected FILE:LINE: message (the expectation is the fixture's first line).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = DEIXIS_SOURCE_DIR;

// Every profile we ship loads, and every operator type it names is registered.
TEST(Profiles, EveryShippedProfileLoads) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "profiles")) {
    if (entry.path().extension() != ".yaml") continue;
    std::vector<graph::ProfileError> errors = LoadErrors(entry.path().string());
    std::string all;
    for (const auto& e : errors) all += e.ToString() + "\n";
    EXPECT_TRUE(errors.empty()) << all;
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(Profiles, SimPutsEverythingInOneProcessWithDefaultsFilledIn) {
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile((kSource / "profiles/sim.yaml").string(),
                                 graph::Registry::Global(), &spec, &errors));
  ASSERT_EQ(spec.processes.size(), 1u);
  for (const auto& op : spec.operators) EXPECT_EQ(op.process, "main") << op.name;
  const auto& features = spec.operators[spec.OperatorIndex("features")];
  EXPECT_EQ(features.params.GetString("min_tracking"), "inferred");  // a default
  EXPECT_EQ(features.inputs[0].period_ns, 100'000'000);
  EXPECT_EQ(features.budget_ns, 2'000'000);
  // Relative paths resolve against the profile's folder.
  const auto& ingest = spec.operators[spec.OperatorIndex("ingest")];
  EXPECT_EQ(ingest.params.GetString("source"), "sim");
  EXPECT_TRUE(fs::path(ingest.params.GetString("scenario")).is_absolute());
}

// `transport: qos:` per topic over the defaults of its type: the floor plane is latched.
TEST(Profiles, TopicQosComesFromTheProfileOverTheTypesDefault) {
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  const std::string path = (fs::temp_directory_path() / "qos_profile.yaml").string();
  std::ofstream(path) << "extends: " << (kSource / "profiles/sim.yaml").string() << "\n"
                      << "transport: {qos: {body: {reliability: best_effort, depth: 2}}}\n";
  ASSERT_TRUE(graph::LoadProfile(path, graph::Registry::Global(), &spec, &errors))
      << errors[0].ToString();
  const graph::TopicQos body = spec.transport.QosOf("body", "BodyFrame");
  EXPECT_FALSE(body.reliable);
  EXPECT_EQ(body.depth, 2);
  EXPECT_FALSE(body.transient_local);
  const graph::TopicQos floor = spec.transport.QosOf("floor", "FloorPlane");
  EXPECT_TRUE(floor.reliable);
  EXPECT_TRUE(floor.transient_local);
  EXPECT_EQ(floor.depth, 1);
  const graph::TopicQos gestures = spec.transport.QosOf("gestures", "GestureEvent");
  EXPECT_TRUE(gestures.reliable);
  EXPECT_EQ(gestures.depth, 8);
  EXPECT_FALSE(gestures.transient_local);
}

struct Expectation {
  int line;
  std::string text;
};

Expectation ReadExpectation(const fs::path& p) {
  std::ifstream f(p);
  std::string first;
  std::getline(f, first);
  const std::string tag = "# expect: ";
  EXPECT_EQ(first.rfind(tag, 0), 0u) << p << " has no `# expect: LINE: message` first line";
  std::string rest = first.substr(tag.size());
  size_t colon = rest.find(": ");
  return {std::stoi(rest.substr(0, colon)), rest.substr(colon + 2)};
}

class BrokenProfile : public ::testing::TestWithParam<std::string> {};

// The loader names the file, the line and what is wrong.
TEST_P(BrokenProfile, FailsWithItsExpectedError) {
  const fs::path p = kSource / "tests/fixtures/profiles/broken" / GetParam();
  const Expectation want = ReadExpectation(p);
  std::vector<graph::ProfileError> errors = LoadErrors(p.string());
  ASSERT_FALSE(errors.empty()) << p << " loaded without error";
  std::string all;
  bool found = false;
  for (const auto& e : errors) {
    all += e.ToString() + "\n";
    found |= e.loc.file == p.string() && e.loc.line == want.line &&
             e.message.find(want.text) != std::string::npos;
  }
  EXPECT_TRUE(found) << "expected " << p.string() << ":" << want.line << ": " << want.text
                     << "\ngot:\n"
                     << all;
}

std::vector<std::string> BrokenFixtures() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kSource / "tests/fixtures/profiles/broken"))
    if (entry.path().extension() == ".yaml" && entry.path().stem() != "base_for_deployment")
      names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BrokenProfile, ::testing::ValuesIn(BrokenFixtures()),
                         [](const auto& info) {
                           std::string n = fs::path(info.param).stem().string();
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// A topic written from outside the graph (the tracker bridge): a deployment may wire an input to
// it, and the topic knows the host it comes from.
TEST(Profiles, ADeploymentMayReadATopicWrittenOutsideTheGraph) {
  const fs::path dir = fs::temp_directory_path() / "deixis_external_profile";
  fs::create_directories(dir);
  {
    std::ofstream(dir / "base.yaml") << R"(
operators:
  ingest: {type: depth_ingest, outputs: {body: body}}
  features: {type: skeleton_features, inputs: {body: body}, outputs: {features: features}}
)";
    std::ofstream(dir / "live.yaml") << R"(
extends: base.yaml
hosts: {robot: {address: 10.0.0.2}}
processes: {main: {host: robot}}
external:
  tracker.body: {type: BodyFrame}
operators:
  ingest:
    params: {source: external}
    inputs:
      tracker_body: {topic: tracker.body, period_ms: 300}
)";
  }
  graph::GraphSpec spec;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(
      graph::LoadProfile((dir / "live.yaml").string(), graph::Registry::Global(), &spec, &errors))
      << (errors.empty() ? "" : errors[0].ToString());
  const graph::TopicSpec& t = spec.topics[spec.TopicIndex("tracker.body")];
  EXPECT_TRUE(t.external());
  EXPECT_EQ(t.external_host, "robot");  // the profile's only host
  EXPECT_EQ(t.producer, -1);
  ASSERT_EQ(t.consumers.size(), 1u);
  EXPECT_EQ(spec.operators[t.consumers[0].op].name, "ingest");
  EXPECT_FALSE(spec.topics[spec.TopicIndex("body")].external());
  fs::remove_all(dir);
}

// The robot's two-laptop deployment runs the operators as robot.yaml sets them, only placed.
TEST(Profiles, TheRobotsTwoLaptopsRunItsOneProcessProfileSplit) {
  graph::GraphSpec one, two;
  std::vector<graph::ProfileError> errors;
  ASSERT_TRUE(graph::LoadProfile((kSource / "profiles/robot.yaml").string(),
                                 graph::Registry::Global(), &one, &errors));
  ASSERT_TRUE(graph::LoadProfile((kSource / "profiles/robot-laptops.yaml").string(),
                                 graph::Registry::Global(), &two, &errors));
  ASSERT_EQ(one.operators.size(), two.operators.size());
  for (size_t i = 0; i < one.operators.size(); ++i) {
    const auto &a = one.operators[i], &b = two.operators[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.params.values(), b.params.values()) << a.name;
    ASSERT_EQ(a.inputs.size(), b.inputs.size()) << a.name;
    for (size_t k = 0; k < a.inputs.size(); ++k) {
      EXPECT_EQ(a.inputs[k].topic, b.inputs[k].topic) << a.name;
      EXPECT_EQ(a.inputs[k].queue, b.inputs[k].queue) << a.name;
      EXPECT_EQ(a.inputs[k].policy, b.inputs[k].policy) << a.name;
      EXPECT_EQ(a.inputs[k].period_ns, b.inputs[k].period_ns) << a.name;
    }
  }
  EXPECT_EQ(two.topics[two.TopicIndex("tracker.body")].external_host, "kinect-laptop");
  EXPECT_EQ(two.operators[two.OperatorIndex("actuation")].process, "robot");
  EXPECT_EQ(two.operators[two.OperatorIndex("ingest")].process, "kinect");
}

// A declared back edge closes a loop legally and does not count in the topological order.
TEST(Profiles, BackEdgeMakesALoopLegal) {
  graph::GraphSpec spec = LoadText(R"(
operators:
  src: {type: test_source, outputs: {out: frames}}
  a: {type: test_relay, inputs: {in: {topic: frames}}, outputs: {out: forward}}
  b: {type: test_relay, inputs: {in: forward}, outputs: {out: looped}}
  c: {type: test_relay, inputs: {in: {topic: looped, back_edge: true}}, outputs: {out: back}}
)");
  ASSERT_EQ(spec.topo_order.size(), 4u);
}

// A back edge must not block: a full loop could then wait on itself forever.
TEST(Profiles, BackEdgeWithBlockPolicyIsRefused) {
  std::vector<graph::ProfileError> errors = LoadErrors(WriteTemp("be.yaml", R"(
operators:
  a: {type: test_relay, inputs: {in: {topic: looped, back_edge: true, policy: block}}, outputs: {out: forward}}
  b: {type: test_relay, inputs: {in: forward}, outputs: {out: looped}}
)"));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("deadlock"), std::string::npos) << errors[0].message;
}

// All errors are reported at once, not only the first.
TEST(Profiles, ReportsEveryErrorAtOnce) {
  std::vector<graph::ProfileError> errors = LoadErrors(WriteTemp("many.yaml", R"(
operators:
  a: {type: nope}
  b: {type: test_source, params: {count: -4, bogus: 1}}
)"));
  EXPECT_EQ(errors.size(), 3u);
}

// Thousands of broken operators print a bounded report: each missing-topic error listed every topic
// (8,000 operators: 1.28 GB of errors); now the closest names, at most eight, and at most 100
// errors, then one line that counts the rest.
TEST(Profiles, ErrorsOfAHugeBrokenProfileAreCappedAndSummarised) {
  std::string yaml = "operators:\n  src: {type: test_source, outputs: {out: frames}}\n";
  for (int i = 0; i < 8000; ++i) {
    yaml += fmt::format(
        "  s{}: {{type: test_sink, inputs: {{in: {{topic: framez, policy: block}}}}}}\n", i);
    yaml += fmt::format("  t{}: {{type: test_source, outputs: {{out: topic{}}}}}\n", i, i);
  }
  std::vector<graph::ProfileError> errors = LoadErrors(WriteTemp("huge.yaml", yaml));
  ASSERT_EQ(errors.size(), 101u);
  size_t bytes = 0;
  for (const auto& e : errors) bytes += e.ToString().size();
  EXPECT_LT(bytes, 100'000u);
  EXPECT_NE(
      errors[0].message.find("reads topic 'framez', which no operator produces (topics: frames, "),
      std::string::npos)
      << errors[0].message;  // the closest name first
  EXPECT_NE(errors[0].message.find("and 799"), std::string::npos)
      << errors[0].message;  // and the health topics
  EXPECT_EQ(errors.back().message, "7900 more errors not shown (the first 100 are above)");
}

TEST(Profiles, MissingFileIsAClearError) {
  std::vector<graph::ProfileError> errors = LoadErrors("/nonexistent/profile.yaml");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].ToString(), "/nonexistent/profile.yaml:0: cannot open the profile file");
}

// A folder given as a profile was an uncaught std::ios_failure (abort).
TEST(Profiles, AFolderIsNotAProfile) {
  const std::string dir = (kSource / "tests/fixtures/profiles/broken/extends_folder.d").string();
  std::vector<graph::ProfileError> errors = LoadErrors(dir);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].ToString(), dir + ":0: is a folder, not a profile file");
}

}  // namespace
}  // namespace deixis::testing
