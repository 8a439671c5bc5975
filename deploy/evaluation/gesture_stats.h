// How people perform the gestures, measured on labelled recordings: what the simulator's users
// are drawn from (duration, amplitude and speed of each gesture, and their spread between people).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "operators/datasets/datasets.h"
#include "operators/simulator/sim_body.h"

namespace deixis::eval {

// One figure over people: the mean over each subject's instances, then mean and std across
// subjects.
struct Spread {
  double mean = 0, std = 0;
  int subjects = 0, instances = 0;
  double min = 0, max = 0;  // over the instances themselves
};

struct GestureStats {
  // name -> spread, e.g. "duration_s", "hand_lateral_p2p_m", "frequency_hz"
  std::map<std::string, std::map<std::string, Spread>> by_gesture;
};

GestureStats MeasureGestures(const std::vector<ingest::Sequence>& seqs);

// How many times a signal crosses its mean, with a dead band of a tenth of its range (the 5th
// to 95th percentile) on either side so that noise does not count: a wave's half swings from the
// hand's sideways offsets (gesture-stats' half_swings). NaN for fewer than 4 samples.
double HalfSwings(const std::vector<double>& v);

// The median sideways travel of a swing, extreme to extreme, over a signal's half swings as
// HalfSwings finds them (the extreme of each stretch beyond the dead band, the travel between
// consecutive ones); NaN with fewer than two such stretches.
double SwingTravel(const std::vector<double>& v);
// The median over those swings of how far a second signal `h` (the hand's height) ranges during
// each, over the swing's travel in `x`; NaN without two extremes or with h not matching x.
double SwingRise(const std::vector<double>& x, const std::vector<double>& h);

// Which end of its swing a raised hand reaches first, from its outward offsets from the shoulder
// over the frames it is raised, in order: 1 the outer end, 0 the inner one, NaN when there are
// too few frames or no swing. The ends are the 5th and 95th percentiles; the first frame within a
// quarter of the range of one of them decides (gesture-stats' outward_first_share).
double OutwardFirst(const std::vector<double>& raised_offsets);

// The simulator's population from these figures (NaN where the data do not measure one).
sim::Population PopulationFrom(const GestureStats& st, const std::string& provenance);

}  // namespace deixis::eval
