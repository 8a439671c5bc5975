// Deterministic replay: the source topics of a graph from a capture, the graph driven on the
// virtual clock in a fixed order on one thread, every other captured topic compared message by
// message with what the graph now produces (graph/compare.h: header.trace masked; times within
// a tolerance for captures made live).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "graph/compare.h"
#include "graph/profile.h"
#include "graph/registry.h"

namespace deixis::graph {

struct ReplayOptions {
  // Rewrite the capture with the outputs of this replay (the inputs stay as they were).
  bool update = false;
  // < 0: 0 for a capture made on the virtual clock, 5 ms for one made live.
  int64_t time_tolerance_ns = -1;
};

struct ReplayDifference {
  std::string topic;
  uint64_t seq = 0;       // the captured message's sequence number
  size_t index = 0;       // its position among the topic's messages
  FieldDifference field;  // or field "message count" when one side has more messages
};

struct ReplayResult {
  size_t inputs = 0;                    // source messages fed
  size_t compared = 0;                  // output messages compared
  std::map<std::string, size_t> per_topic;  // compared, by topic
  std::vector<std::string> input_topics;
  // Topics the profile produces that the capture has no channel for (then the replay is an error,
  // unless it updates the capture).
  std::vector<std::string> missing_topics;
  std::optional<ReplayDifference> first;
  double wall_s = 0, capture_s = 0;     // replay time and the capture's span
  int64_t tolerance_ns = 0;
  std::string capture_clock;            // "virtual" or "steady"
};

Status Replay(const std::string& capture, const GraphSpec& spec, const Registry& registry, const ReplayOptions& options,
              ReplayResult* result);

}  // namespace deixis::graph
