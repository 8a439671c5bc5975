// Deterministic replay of a capture (graph/capture.h), two ways:
//
//   exact   (the default) each operator that is not a source is driven by its own recorded
//           invocations (graph/invocation_log.h): the captured messages it read, in its order, at
//           the clock times its context gave it, with the capture's seed. Every output must be the
//           captured one byte for byte (header.trace aside: when each hop received and emitted is a
//           measurement), with no time tolerance, whether the capture was made on the virtual clock
//           or live, single-threaded or threaded, or in one process of a deployment (its inputs
//           from other processes are captured like any other). Needs the capture's invocation logs.
//   system  the source topics of a graph from a capture, the graph driven afresh on the virtual
//           clock in a fixed order on one thread, every other captured topic compared message by
//           message: does the graph as a whole still make the same decisions? For a live capture,
//           times are not compared but measured (how far the replay's stamps are from the
//           capture's), unless a tolerance is asked for.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "graph/compare.h"
#include "graph/profile.h"
#include "graph/registry.h"

namespace deixis::graph {

enum class ReplayMode { kExact, kSystem };

struct ReplayOptions {
  ReplayMode mode = ReplayMode::kExact;
  // System replay only: rewrite the capture with the outputs of this replay (the inputs stay as
  // they were; the invocation logs are those of this replay).
  bool update = false;
  // System replay only. < 0: 0 for a capture made on the virtual clock; for one made live, times
  // are not compared, their shifts are reported (time_shifted, max_time_shift_ns).
  int64_t time_tolerance_ns = -1;
};

struct ReplayDifference {
  std::string topic;
  uint64_t seq = 0;       // the captured message's sequence number
  size_t index = 0;       // its position among the topic's messages
  FieldDifference field;  // or field "message count" when one side has more messages
  // Exact replay: the operator that produced it and the invocation that did, e.g. "#41 (input
  // body: message #40 of topic body, at 1.334 s)".
  std::string op, invocation;
};

struct ReplayResult {
  std::string mode;     // "exact" or "system"
  size_t inputs = 0;    // source messages fed (system), captured messages read (exact)
  size_t compared = 0;  // output messages compared
  std::map<std::string, size_t> per_topic;  // compared, by topic
  std::vector<std::string> input_topics;
  // Topics the profile produces that the capture has no channel for (then the replay is an error,
  // unless it updates the capture).
  std::vector<std::string> missing_topics;
  std::optional<ReplayDifference> first;
  double wall_s = 0, capture_s = 0;       // replay time and the capture's span
  double open_s = 0;                      // exact: of wall_s, opening the operators (models, files)
  int64_t tolerance_ns = 0;               // system: < 0 when times were measured, not compared
  std::string capture_clock;              // "virtual" or "steady"
  std::string capture_mode;               // "single" or "threaded" ("" in a capture without logs)
  std::string process;                    // the captured process (exact)
  size_t operators = 0, invocations = 0;  // exact: operators driven and their invocations
  uint64_t log_bytes = 0;                 // the capture's invocation logs
  size_t time_shifted = 0;                // system, live capture: messages whose times differ
  int64_t max_time_shift_ns = 0;          // and the largest difference
};

Status Replay(const std::string& capture, const GraphSpec& spec, const Registry& registry,
              const ReplayOptions& options, ReplayResult* result);

}  // namespace deixis::graph
