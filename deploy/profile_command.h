// `deixis profile PROFILE --out DIR`: a latency profiling run (live clock, real time) and its
// report: per operator and per edge latency percentiles from the headers' trace stamps (so they
// hold across processes too), end-to-end latencies from each sensor frame's origin to each topic
// and from each recognised gesture's end to the robot's first response, deadline misses, a Chrome
// trace (Perfetto) with one track per operator, and an HTML report with histograms and a timeline.
#pragma once

#include <string>

namespace deixis::cli {

struct ProfileOptions {
  std::string profile, out_dir;
  double duration_s = -1;  // < 0: until the sources end
  std::string process;
};

int Profile(const ProfileOptions& o);

}  // namespace deixis::cli
