// Profiles: the declarative graph (YAML), loaded and validated against the operator registry before
// anything runs. Every error names the file and line, what is wrong and what to do.
//
//   name: hri
//   operators:
//     features:                      # one line per operator saying why it is there
//       type: skeleton_features
//       params: {normalize_wave_distance: false}
//       inputs:
//         body: {topic: body, period_ms: 50, queue: 4, policy: keep_last}
//       outputs: {features: features}
//       budget_ms: 2                 # handling time per message
//   deadlines:
//     end_to_end:
//       - {name: gesture_to_response, from: gestures, to: robot.commands, budget_ms: 300}
//
// A deployment profile says `extends: hri.yaml` and may only place operators (process, hosts),
// change parameters, queue knobs and deadlines; it never adds or removes an operator or an edge.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "graph/operator.h"
#include "graph/qos.h"
#include "graph/registry.h"

namespace deixis::graph {

struct Loc {
  std::string file;
  int line = 0;  // 1-based; 0 when unknown
};

struct ProfileError {
  Loc loc;
  std::string message;
  std::string ToString() const;  // "FILE:LINE: message"
};

enum class QueuePolicy { kKeepLast, kBlock };
std::string_view QueuePolicyName(QueuePolicy p);

struct InputSpec {
  std::string port;
  std::string topic;
  int queue = 8;  // bounded queue depth
  QueuePolicy policy = QueuePolicy::kKeepLast;
  int64_t period_ns = 0;   // 0: no period deadline
  bool back_edge = false;  // closes a declared loop (e.g. RobotStatus back to dialogue)
  Loc loc;
};

struct OutputSpec {
  std::string port;
  std::string topic;
  Loc loc;
};

struct OperatorSpec {
  std::string name;
  std::string type;
  std::string doc;
  Params params;
  std::vector<InputSpec> inputs;    // in contract order
  std::vector<OutputSpec> outputs;  // in contract order
  std::string process;
  int64_t budget_ns = 0;  // 0: no budget
  Loc loc;
};

struct EndToEndSpec {
  std::string name;
  std::string from;  // topic whose message's stamp_ns starts the clock
  std::string to;    // topic whose first message caused by it stops it
  int64_t budget_ns = 0;
  Loc loc;
};

struct HostSpec {
  std::string name;
  std::string address;
  Loc loc;
};

struct ProcessSpec {
  std::string name;
  std::string host;
  Loc loc;
};

// threaded: one thread per operator; single: one thread, the operators in a fixed order.
enum class ExecutorMode { kSingle, kThreaded };
const char* ExecutorModeName(ExecutorMode m);  // "single", "threaded": the profile's words

struct ExecutorSpec {
  ExecutorMode mode = ExecutorMode::kThreaded;
  bool trace = true;  // per-hop trace stamps in every header
  uint64_t seed = 1;
  double duration_s = 0;  // stop after this much (clock) time; 0: when the sources end
};

// `transport:` of a profile: how topics cross processes and hosts (Cyclone DDS). Which path a
// topic takes (in process, shared memory, UDP) follows from the placement; a profile never says.

struct TransportSpec {
  uint32_t domain = 0;
  std::string system;  // topic-name prefix that keeps systems apart (default: the profile's name)
  bool shared_memory = true;  // between processes of one host, when iceoryx's RouDi runs
  bool multicast = false;     // discovery by unicast to the hosts' addresses unless set
  // `qos: {TOPIC: {reliability: reliable|best_effort, depth: N, durability:
  // volatile|transient_local}}` over DefaultQos of each topic's type.
  std::map<std::string, TopicQos> qos;
  // The configuration a RouDi that deixis did not start runs with (`iox-roudi -c FILE`), for the
  // check of message sizes against its memory pools; see dds::RouDiPools for the default.
  std::string roudi_config;
  // DDS Security (`security: DIR`, resolved against the profile's folder): the folder `deixis keys`
  // made for this system: its CA, one identity per process, signed governance and permissions.
  // Every participant then authenticates, and only the process that produces a topic may write it.
  std::string security;
  TopicQos QosOf(const std::string& topic, std::string_view type) const {
    auto it = qos.find(topic);
    return it != qos.end() ? it->second : DefaultQos(type);
  }
};

// `record:` of a profile: capture these topics (all when empty) of every run to `out` (MCAP).
struct RecordSpec {
  bool enabled = false;
  std::vector<std::string> topics;
  std::string out;         // resolved against the profile's folder
  bool visualize = false;  // add Foxglove visualization channels
  bool invocations =
      true;  // what each operator saw: exact replay needs it (graph/invocation_log.h)
};

struct TopicSpec {
  std::string name;
  std::string type;
  int producer =
      -1;  // operator index; -1 for the runtime's own topics (health.*) and external ones
  int producer_port = -1;
  struct Consumer {
    int op;
    int port;
  };
  std::vector<Consumer> consumers;
  // A topic written by a program outside the graph (`external:`, e.g. a body tracker through
  // deploy/tracker): the host it writes from; empty for every other topic.
  std::string external_host;
  bool external() const { return !external_host.empty(); }
};

// The runtime's own topics.
inline constexpr std::string_view kDeadlineTopic = "health.deadlines";
inline constexpr std::string_view kHealthTopic = "health.events";

struct GraphSpec {
  std::string file;
  std::string name;
  std::vector<OperatorSpec> operators;  // sorted by name
  std::vector<TopicSpec> topics;        // sorted by name
  std::vector<int> topo_order;          // operator indices, producers before consumers
  std::vector<EndToEndSpec> end_to_end;
  std::vector<HostSpec> hosts;
  std::vector<ProcessSpec> processes;
  ExecutorSpec executor;
  RecordSpec record;
  TransportSpec transport;

  int OperatorIndex(const std::string& name) const;
  int TopicIndex(std::string_view name) const;
};

// Loads `path` (and what it extends), validates it against `registry` and fills `out`.
// Returns false with every error found (not only the first) in `errors`.
bool LoadProfile(const std::string& path, const Registry& registry, GraphSpec* out,
                 std::vector<ProfileError>* errors);

}  // namespace deixis::graph
