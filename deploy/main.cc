// deixis: the command line (DESIGN.md section 9). Exit codes: 0 success, 1 a failed check or bad
// input (with a message saying what and where), 2 a usage error. Each command is one file of
// deploy/ (NAME_command.cc); this one parses the arguments and calls it.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "deploy/deploy_command.h"
#include "deploy/describe_command.h"
#include "deploy/keys_command.h"
#include "deploy/listen_command.h"
#include "deploy/profile_command.h"
#include "deploy/recognition_commands.h"
#include "deploy/replay_command.h"
#include "deploy/run_command.h"
#include "deploy/segment_command.h"
#include "deploy/simulate_command.h"
#include "operators/speech/speech.h"

// A run's length: finite, positive, at most 1e7 s (CLI::Range lets NaN through).
const CLI::Validator kDuration(
    [](const std::string& v) -> std::string {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !std::isfinite(d) || d <= 0 || d > 1e7)
        return "a number of seconds in (0, 1e7], got '" + v + "'";
      return "";
    },
    "SECONDS");

int Main(int argc, char** argv) {
  CLI::App app{"deixis: real-time gesture-based human-robot interaction"};
  app.require_subcommand(1);

  std::string profile, process, report, json;
  bool fast = false, quiet = false;
  double duration = -1;

  auto* check = app.add_subcommand("check", "validate a profile; FILE:LINE: message per error");
  check->add_option("PROFILE", profile, "profile YAML")->required();

  auto* describe = app.add_subcommand("describe", "every registered operator with its contract");
  describe->add_option("--json", json, "also write the contracts as JSON");
  std::string describe_md;
  describe->add_option("--markdown", describe_md,
                       "also write the operators' reference (docs/operators.md) as Markdown");

  auto* run = app.add_subcommand("run", "run the graph (or one process of it)");
  run->add_option("PROFILE", profile, "profile YAML")->required();
  run->add_option("--process", process, "run only the operators placed in this process");
  run->add_flag("--fast", fast, "virtual clock, single thread: as fast as the machine allows");
  run->add_option("--report", report, "write the run report as JSON");
  run->add_option("--duration", duration, "stop after this many seconds of (clock) time")
      ->check(kDuration);
  run->add_flag("--quiet", quiet, "do not print health events");

  deixis::cli::TrainArgs train_args;
  auto* train = app.add_subcommand("train", "LOSOCV grid search of the recognisers' parameters");
  train
      ->add_option("--data", train_args.data,
                   "dataset folders (layout of ../shared/data/hr2i_hupba)")
      ->required()
      ->expected(1, -1);
  train->add_option("--out", train_args.out, "write the chosen parameters here")->required();
  train->add_option("--models", train_args.models,
                    "folder with the reference recordings (default: hr2i_extras beside the data)");
  train->add_option("--grid", train_args.grid, "override a range: NAME=FROM:TO:STEP or NAME=VALUE")
      ->expected(0, -1);
  train->add_flag("--no-cv", train_args.no_cv, "skip the leave-one-subject-out folds");
  train
      ->add_option("--face-method", train_args.face_method,
                   "paper (eq. 1 + DTW) or swings (head oscillation)")
      ->check(CLI::IsMember({"paper", "swings"}));
  train
      ->add_option("--wave-method", train_args.wave_method,
                   "dtw (the paper), swings (hand oscillation) or both")
      ->check(CLI::IsMember({"dtw", "swings", "both"}));
  train
      ->add_option("--select", train_args.select,
                   "best (the paper: the best configuration), plateau (the best mean over it and "
                   "its grid neighbours) or nested (per gesture, the one of the two that an inner "
                   "leave-one-subject-out prefers)")
      ->check(CLI::IsMember({"best", "plateau", "nested"}));
  train
      ->add_option("--tie", train_args.tie,
                   "how a tie of the best F1 is broken: centre (the configuration furthest inside "
                   "the tied region of the grid) or jaccard (the best mean Jaccard)")
      ->check(CLI::IsMember({"centre", "jaccard"}));
  train->add_flag("--normalize-wave", train_args.normalize_wave, "divide δw by the arm length");
  train->add_option("--json", train_args.json, "write the figures as JSON");
  train->add_option("--plots", train_args.plots,
                    "write the two Fig. 8 plots (SVG) into this folder");

  deixis::cli::EvalArgs eval_args;
  auto* evalc = app.add_subcommand("eval", "F1 / Jaccard per gesture on labelled recordings");
  evalc->add_option("--data", eval_args.data, "dataset folders")->required()->expected(1, -1);
  evalc->add_option("--params", eval_args.params, "parameters written by deixis train")->required();
  evalc->add_option("--json", eval_args.json, "write the figures as JSON");
  evalc->add_option("--plots", eval_args.plots,
                    "write the two Fig. 8 plots (SVG) into this folder");

  deixis::cli::StatsArgs stats_args;
  auto* stats =
      app.add_subcommand("gesture-stats", "how people perform the gestures in labelled recordings");
  stats->add_option("--data", stats_args.data, "dataset folders")->required()->expected(1, -1);
  stats->add_option("--json", stats_args.json, "write the figures as JSON");
  stats->add_option("--population", stats_args.population,
                    "write the simulated users' population (figures and wave styles) to this file");

  deixis::cli::ModelArgs model_args;
  auto* model =
      app.add_subcommand("model", "build a gesture's reference model from a labelled example");
  model->add_option("--from", model_args.from, "a skeleton CSV (with _faces.csv for nod/negate)")
      ->required();
  model->add_option("--gesture", model_args.gesture, "wave, nod or negate")->required();
  model->add_option("--into", model_args.into, "the parameter file whose model it replaces")
      ->required();
  model->add_option("--begin", model_args.begin, "first frame of the example (1-based)");
  model->add_option("--end", model_args.end, "last frame of the example (1-based)");

  deixis::cli::SegmentArgs seg_args;
  deixis::cli::SimulateOptions sim_opt;
  // The embedded default: from the checkout one stands in, else the one this program was built
  // from.
  sim_opt.profile = std::filesystem::exists("profiles/sim.yaml") ? "profiles/sim.yaml"
                                                                 : DEIXIS_SOURCE_DIR
                        "/profiles/sim.yaml";
  auto* simulate = app.add_subcommand(
      "simulate", "Monte-Carlo user tests in simulation: the paper's Tables 2 and 3");
  simulate->add_option("--users", sim_opt.users,
                       "simulated users (default 30, as the paper's tests)");
  simulate->add_option("--seed", sim_opt.seed, "the same seed gives the same users and results");
  simulate->add_option("--profile", sim_opt.profile,
                       "the graph to run them through (default profiles/sim.yaml)");
  simulate->add_option("--out", sim_opt.out_dir,
                       "where each user's scenario, profile and ground truth go");
  simulate
      ->add_option("--voice-share", sim_opt.voice_share,
                   "share of users answering by voice (default 0.25)")
      ->check(CLI::Range(0.0, 1.0));
  simulate->add_option("--threads", sim_opt.threads, "users run in parallel (default: the cores)");
  simulate->add_option("--json", sim_opt.json, "write the figures as JSON");
  sim_opt.population = std::filesystem::exists("profiles/scenarios/population.yaml")
                           ? "profiles/scenarios/population.yaml"
                           : DEIXIS_SOURCE_DIR "/profiles/scenarios/population.yaml";
  simulate->add_option(
      "--population", sim_opt.population,
      "who the users are: figures and wave styles from deixis gesture-stats --population "
      "(default profiles/scenarios/population.yaml)");
  std::string rec_profile, rec_out, rec_topics, rec_report, rec_process;
  bool rec_fast = false, rec_visualize = false;
  double rec_duration = -1;
  auto* record = app.add_subcommand("record", "run the graph and capture its messages to MCAP");
  record->add_option("PROFILE", rec_profile, "profile YAML")->required();
  record->add_option("--out", rec_out, "the capture (.mcap)")->required();
  record->add_option("--topics", rec_topics, "comma-separated topics (default: all)");
  record->add_option("--process", rec_process,
                     "run and capture only this process of a multi-process profile");
  record->add_flag("--fast", rec_fast, "virtual clock, single thread");
  record->add_option("--duration", rec_duration, "stop after this many seconds of (clock) time")
      ->check(kDuration);
  record->add_option("--report", rec_report, "write the run report as JSON");
  record->add_flag("--visualize", rec_visualize,
                   "add Foxglove channels: skeleton, floor, pointing ray, objects, depth cloud");
  std::string rp_capture, rp_profile, rp_json;
  bool rp_update = false, rp_system = false;
  double rp_tolerance_ms = -1;
  auto* replay = app.add_subcommand(
      "replay", "feed a capture's sources to the graph and compare every output");
  replay->add_option("CAPTURE", rp_capture, "the capture (.mcap)")->required();
  replay->add_option("PROFILE", rp_profile, "profile YAML")->required();
  replay->add_flag("--system", rp_system,
                   "re-drive the capture's sources through the graph, scheduled afresh (default: "
                   "exact, each operator "
                   "driven by its recorded invocations)");
  replay->add_flag("--update", rp_update,
                   "rewrite the capture's outputs with a system replay's (implies --system)");
  replay->add_option(
      "--tolerance-ms", rp_tolerance_ms,
      "system replay: times (*_ns fields) may differ by this much (default: 0 for a virtual-clock "
      "capture; for a live one times are measured, not compared)");
  replay->add_option("--json", rp_json, "write the summary as JSON");
  std::string dep_profile, dep_host;
  bool dep_print = false;
  auto* deploy = app.add_subcommand("deploy", "start (or print) what runs on one host, supervised");
  deploy->add_option("PROFILE", dep_profile, "profile YAML")->required();
  deploy->add_option("--host", dep_host, "the host, as the profile names it")->required();
  deploy->add_flag("--print", dep_print,
                   "print the processes and the generated Cyclone DDS and RouDi configurations");
  std::string keys_profile, keys_out;
  bool keys_force = false;
  auto* keys = app.add_subcommand(
      "keys", "make a system's DDS Security CA, host identities, governance and permissions");
  keys->add_option("PROFILE", keys_profile,
                   "profile YAML (its hosts, processes, topics and domain)")
      ->required();
  keys->add_option("--out", keys_out,
                   "the folder to write them to (the profile's transport: {security: DIR})")
      ->required();
  keys->add_flag("--force", keys_force, "make a new CA even if the folder holds one");
  deixis::cli::ProfileOptions prof;
  auto* profilec = app.add_subcommand(
      "profile", "a latency profiling run: percentiles, Chrome trace, HTML report");
  profilec->add_option("PROFILE", prof.profile, "profile YAML")->required();
  profilec->add_option("--out", prof.out_dir, "folder for profile.json, trace.json and report.html")
      ->required();
  profilec->add_option("--duration", prof.duration_s, "stop after this many seconds")
      ->check(kDuration);
  profilec->add_option("--process", prof.process,
                       "profile only the operators placed in this process");
  std::string in_capture, in_json, in_topic;
  bool in_events = false;
  auto* inspect = app.add_subcommand("inspect", "channels, messages and time span of a capture");
  inspect->add_option("CAPTURE", in_capture, "the capture (.mcap)")->required();
  inspect->add_option("--json", in_json, "write it as JSON");
  inspect->add_option("--topic", in_topic,
                      "print that topic's messages, one JSON line each (log time, message)");
  inspect->add_flag("--events", in_events,
                    "print the recognised gestures: topic gesture arm begin_frame end_frame");
  std::vector<std::string> listen_wavs;
  std::string listen_json, listen_model = deixis::speech::kDefaultModelDir;
  auto* listen =
      app.add_subcommand("listen", "yes/no answers in WAV recordings, recognised by pocketsphinx");
  listen->add_option("WAV", listen_wavs, "16-bit PCM WAV files (any rate: resampled to 16 kHz)")
      ->required();
  listen->add_option("--model", listen_model, "pocketsphinx acoustic model folder");
  listen->add_option("--json", listen_json, "write the answers as JSON");
  auto* segment =
      app.add_subcommand("segment", "the plane and object clusters of one PCD file or depth image");
  segment->add_option("CLOUD", seg_args.cloud, "a .pcd file or a 16-bit depth .tiff (mm)")
      ->required();
  segment->add_option("--target", seg_args.target,
                      "X,Y,Z: only cluster within --radius of it (m, y up)");
  segment->add_option("--radius", seg_args.radius, "m (default 0.55)");
  segment->add_option("--tolerance", seg_args.tolerance,
                      "d_th of the clustering, m (default 0.02)");
  segment->add_option("--threshold", seg_args.threshold,
                      "plane inlier distance, m (default 0.015)");
  segment->add_option(
      "--max-tilt", seg_args.max_tilt,
      "largest angle of the plane's normal to the y axis, deg (default 90: the dominant plane)");
  segment->add_option("--min-points", seg_args.min_points, "smallest cluster (default 50)");
  segment->add_option("--intrinsics", seg_args.intrinsics, "fx,fy,cx,cy for a depth image");
  segment->add_option(
      "--json", seg_args.json,
      "write the result as JSON (per cluster its point indices in the file's order)");
  segment->add_option(
      "--method", seg_args.method,
      "euclidean (the paper's clustering) or organized (separates touching objects; default)");
  segment->add_option("--concave-deg", seg_args.concave_deg,
                      "organized: a concave crease sharper than this separates (default 25)");
  deixis::cli::SegmentScoreArgs score_args;
  auto* segscore = app.add_subcommand(
      "segment-score",
      "score both segmentation methods on a folder of labelled mOSD scenes, per category");
  segscore->add_option("DIR", score_args.dir, "a folder of labelled .pcd scenes (mOSD layout)")
      ->required();
  segscore->add_option("--method", score_args.method,
                       "euclidean, organized, both (default), lccp (PCL's supervoxels + LCCP, a "
                       "baseline) or all three");
  segscore->add_option("--categories", score_args.categories,
                       "scene<TAB>category lines (default: the folder's PROVENANCE.md table)");
  segscore->add_option("--concave-deg", score_args.concave_deg,
                       "organized: crease angle, deg (default 25)");
  segscore->add_flag("--scenes", score_args.per_scene, "also print every scene");
  segscore->add_flag("--held-out", score_args.held_out,
                     "also score the organized method with its crease angle and smallest region "
                     "chosen without each scene, and without each scene's category");
  segscore->add_option("--json", score_args.json, "write the figures as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*check) return deixis::cli::Check(profile);
  if (*describe) return deixis::cli::Describe(json, describe_md);
  if (*run) return deixis::cli::Run(profile, process, fast, report, duration, quiet);
  if (*record) {
    std::vector<std::string> topics;
    for (size_t a = 0; a < rec_topics.size();) {
      size_t b = rec_topics.find(',', a);
      if (b == std::string::npos) b = rec_topics.size();
      if (b > a) topics.push_back(rec_topics.substr(a, b - a));
      a = b + 1;
    }
    return deixis::cli::Run(rec_profile, rec_process, rec_fast, rec_report, rec_duration, true,
                            rec_out, topics, rec_visualize);
  }
  if (*replay)
    return deixis::cli::Replay(rp_capture, rp_profile, rp_system, rp_update, rp_tolerance_ms,
                               rp_json);
  if (*profilec) return deixis::cli::Profile(prof);
  if (*deploy)
    return deixis::cli::Deploy(dep_profile, dep_host, dep_print,
                               std::filesystem::canonical("/proc/self/exe").string());
  if (*inspect) return deixis::cli::Inspect(in_capture, in_json, in_topic, in_events);
  if (*keys) return deixis::cli::Keys(keys_profile, keys_out, keys_force);
  if (*train) return deixis::cli::Train(train_args);
  if (*evalc) return deixis::cli::Eval(eval_args);
  if (*model) return deixis::cli::Model(model_args);
  if (*stats) return deixis::cli::GestureStats(stats_args);
  if (*segment) return deixis::cli::Segment(seg_args);
  if (*segscore) return deixis::cli::SegmentScore(score_args);
  if (*simulate) return deixis::cli::Simulate(sim_opt);
  if (*listen) return deixis::cli::Listen(listen_wavs, listen_model, listen_json);
  return 2;
}

// Whatever escapes a command (a bug, or input that a reader did not check) ends the program with
// what it was and exit code 1, never an abort.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "deixis: out of memory (an input declaring a size far larger than it holds?)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deixis: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "deixis: unexpected error\n");
  }
  return 1;
}
