// `deixis train`, `deixis eval` and `deixis model`: the recognisers' training and evaluation on
// labelled recordings (paper 3.1), as in DESIGN.md section 9.
#pragma once

#include <string>
#include <vector>

namespace deixis::cli {

struct TrainArgs {
  std::vector<std::string> data;
  std::string out, models, json, plots;
  std::vector<std::string> grid;
  std::string face_method = "paper";
  std::string wave_method = "dtw";
  std::string select = "nested";
  std::string tie = "centre";
  bool normalize_wave = false;
  bool no_cv = false;
};
int Train(const TrainArgs& a);

struct EvalArgs {
  std::vector<std::string> data;
  std::string params, json, plots;
};
int Eval(const EvalArgs& a);

struct StatsArgs {
  std::vector<std::string> data;
  std::string json;
  std::string population;  // write the simulator's population here
};
int GestureStats(const StatsArgs& a);

struct ModelArgs {
  std::string from, gesture, into;
  int begin = -1, end = -1;  // 1-based frames of the example (default: the whole file)
};
int Model(const ModelArgs& a);

}  // namespace deixis::cli
