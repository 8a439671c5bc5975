// Safety at the robot's edge, through the actuation operator itself (issue #14): random and
// malformed robot commands (tests/graph/test_operators.cc: test_robot_commands) go in; whatever
// they are, each gets one answer, Accepted or Refused with its reason, echoing the action it was
// sent as; nothing with a goal that is not finite, far outside the workspace, or of an unknown
// action is ever accepted; Says are bounded and rate-limited; the run ends, and nothing else is
// lost.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "messages/messages.h"
#include "tests/graph/test_util.h"

namespace deixis::testing {
namespace {

struct Sent {
  int action;
  bool has_goal;
  float x, y, z;
  int text;  // -1: none
  int64_t at_ns;
};

TEST(Actuation, RandomAndMalformedCommandsAreEachAnsweredAndNeverUnsafe) {
  for (int seed : {1, 2, 3}) {
    TestRun run(LoadText(fmt::format(R"(
operators:
  stranger:
    type: test_robot_commands
    params: {{count: 400, seed: {}, every_ms: 20}}
    outputs: {{commands: robot.commands}}
  actuation:
    type: actuation
    params: {{speech_out: none}}
    inputs: {{commands: robot.commands}}
    outputs: {{status: robot.status}}
)",
                                     seed)));
    std::map<uint32_t, Sent> sent;
    std::map<uint32_t, std::vector<std::pair<msg::RobotState, int>>> answers;  // state, action
    std::map<uint32_t, std::string> why;
    ASSERT_TRUE(run.exec
                    ->Tap("robot.commands",
                          [&](const graph::MessagePtr& m) {
                            const auto* c = m->As<msg::RobotCommand>();
                            Sent s{static_cast<int>(c->action()),
                                   c->goal() != nullptr,
                                   0,
                                   0,
                                   0,
                                   c->text() ? static_cast<int>(c->text()->size()) : -1,
                                   c->header()->stamp_ns()};
                            if (c->goal())
                              s.x = c->goal()->x(), s.y = c->goal()->y(), s.z = c->goal()->z();
                            sent[c->id()] = s;
                          })
                    .ok());
    ASSERT_TRUE(
        run.exec
            ->Tap("robot.status",
                  [&](const graph::MessagePtr& m) {
                    const auto* s = m->As<msg::RobotStatus>();
                    answers[s->command_id()].push_back({s->state(), static_cast<int>(s->action())});
                    if (s->state() == msg::RobotState::Refused)
                      why[s->command_id()] = s->detail() ? s->detail()->str() : "";
                  })
            .ok());
    const graph::RunReport report = run.Run();
    ASSERT_EQ(sent.size(), 400u);
    int accepted = 0, refused = 0, unknown = 0, bad_goal = 0;
    std::vector<int64_t> says;
    for (const auto& [id, s] : sent) {
      ASSERT_TRUE(answers.count(id))
          << "command " << id << " (action " << s.action << ") got no answer, seed " << seed;
      const auto& first = answers[id].front();
      EXPECT_TRUE(first.first == msg::RobotState::Accepted ||
                  first.first == msg::RobotState::Refused)
          << id;
      for (const auto& a : answers[id])
        EXPECT_EQ(a.second, s.action) << "command " << id << ": its status names another action";
      const bool goal_kind = s.action == 2 || s.action == 4 || s.action == 5;
      const bool finite = std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z);
      if (first.first == msg::RobotState::Refused) {
        ++refused;
        EXPECT_FALSE(why[id].empty()) << "command " << id << " refused without a reason";
        continue;
      }
      ++accepted;
      EXPECT_LE(s.action, 6) << "command " << id << ": unknown action " << s.action << " accepted";
      if (goal_kind) {
        EXPECT_TRUE(s.has_goal && finite)
            << "command " << id << ": a goal that is not a position accepted";
        // Within the 6 m workspace of wherever the robot is; it never gets beyond 6 m + 6 m from
        // its start, since every goal is within 6 m of it and the test's near goals are.
        EXPECT_LT(std::hypot(s.x, s.z), 14.0f) << id;
        EXPECT_LT(std::fabs(s.y), 8.0f) << id;
      }
      if (s.action == 0) {
        EXPECT_LE(s.text, 300) << "a Say of " << s.text << " characters accepted";
        says.push_back(s.at_ns);
      }
    }
    for (const auto& [id, s] : sent) {
      unknown += s.action > 6;
      bad_goal += (s.action == 2 || s.action == 4 || s.action == 5) &&
                  !(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z));
    }
    // The rate limit: a burst of 6, then 0.5 a second.
    for (size_t i = 0; i < says.size(); ++i) {
      size_t j = i;
      while (j < says.size() && says[j] - says[i] <= 1'000'000'000) ++j;
      EXPECT_LE(j - i, 7u) << "Says accepted within a second from " << says[i];
    }
    // The test really sent what it says it did (a property test that compared nothing fails).
    EXPECT_GT(accepted, 50) << "seed " << seed;
    EXPECT_GT(refused, 50) << "seed " << seed;
    EXPECT_GT(unknown, 10) << "seed " << seed;
    EXPECT_GT(bad_goal, 10) << "seed " << seed;
    for (const auto& op : report.operators) {
      if (op.name == "actuation") {
        EXPECT_EQ(op.errors, 0u) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace deixis::testing
