// `deixis simulate`: Monte-Carlo user tests in simulation (the paper's section 3.3, Tables 2
// and 3), and the taps that turn a run's messages into a scored episode.
#pragma once

#include <string>

#include "deploy/evaluation/episode.h"
#include "graph/clock.h"
#include "graph/executor.h"
#include "graph/profile.h"

namespace deixis::cli {

// Records on `e` what the graph publishes on its truth, gesture, pointing, object, decision,
// answer and robot topics (found by message type).
void AttachEpisode(graph::Executor& exec, const graph::GraphSpec& spec, graph::Clock* clock,
                   eval::Episode* e);

struct SimulateOptions {
  int users = 30;
  uint64_t seed = 1;
  std::string profile;  // the graph (default: profiles/sim.yaml next to the program's sources)
  std::string out_dir;  // each user's scenario, profile and ground truth
  std::string json;
  double voice_share = 0.25;  // users who answer by voice rather than a nod or shake
  int threads = 0;            // 0: the machine's cores
  std::string population;     // who the users are (default: profiles/scenarios/population.yaml)
};

int Simulate(const SimulateOptions& o);

}  // namespace deixis::cli
