// Labelled datasets in the layout of a ../shared/data folder, for training and evaluation.
//
// Layouts understood (each folder's PROVENANCE.md gives the format):
//   hr2i_hupba   HuPBA_seqsN.csv (+ _faces.csv) and GT/gt_HuPBA_seqsN.csv
//                (UserId, GestureType, FirstFrame, LastFrame; 1-based frames; 0 WAVE, 1 NOD,
//                2 NEGATE, 3 POINT_AT, -1 other)
//   utkinect     joints_sSS_eEE.txt and actionLabel.txt: continuous streams, `waveHands` is the
//                wave; only waves are scored (the other gestures do not occur); the other nine
//                actions are `other_activity`
//   hr2i_extras/TestSequence  TestSequenceN.csv and gt_testseqN.csv (GestureType, FirstFrame,
//                LastFrame; 1-based; 0 WAVE, 1 POINT_AT); the users are not known, so each sequence
//                is scored as its own subject, and all seven are one LOSOCV fold (three users
//                recorded them, so a sequence's user is in the others); wave labels there mark each
//                oscillation, so labels of one gesture that touch (at most 10 frames apart) are
//                merged into one instance, as HuPBA labels a whole waving; nod and negate are not
//                scored
//   msr_action3d aAA_sSS_eEE_skeleton3D.txt clips: a01 high arm wave, a02 horizontal arm wave and
//                a11 two hand wave are waves; scored per clip, waves only
#pragma once

#include <array>
#include <string>
#include <vector>

#include "graph/status.h"
#include "operators/datasets/hr2i_reader.h"

namespace deixis::ingest {

enum class Gesture { kWave = 0, kNod = 1, kNegate = 2, kPointAt = 3 };
inline constexpr int kGestureCount = 4;
const char* GestureName(Gesture g);

// A labelled instance, 0-based frames, inclusive.
struct Interval {
  Gesture gesture;
  int begin, end;
};

// A stretch of frames, 0-based, inclusive.
struct FrameSpan {
  int begin, end;
};

struct Sequence {
  std::string dataset;  // hupba, hr2i_test, utkinect or msr
  std::string name;     // e.g. HuPBA_seqs10
  std::string subject;  // who performed it (scored per subject), prefixed with the dataset: hupba/2
  // What leave-one-subject-out leaves out together: the subject, or, where the recordings do not
  // say who is who, every recording that may be the same person (hr2i_test: the seven sequences of
  // three unnamed users). Empty: the subject.
  std::string fold;
  Recording recording;
  std::vector<Interval> labels;  // the four gestures; "other" (-1) segments are not kept
  // Where the person does something that is none of the gestures (false alarms are counted there):
  // UTKinect's nine other actions, MSR Action3D's clips of the 17 other actions, HuPBA's
  // unlabelled stretches at least a second from any label. Not known for hr2i_test.
  std::vector<FrameSpan> other_activity;
  // Gestures whose labels in this sequence are known to be broken, or that the dataset does not
  // label at all: left out of its scores.
  std::array<bool, kGestureCount> unscored{};
  // A segmented clip (one action) rather than a stream: scored per clip (a wave clip with any wave
  // detected is a hit, any other clip with one a false positive).
  bool clip = false;
};

struct Dataset {
  std::vector<Sequence> sequences;
  std::vector<std::string> warnings;  // defects found in the labels and how they were handled
};

// Reads one ground-truth file. Known defects (PROVENANCE.md), handled explicitly:
//  - a header that lacks `UserId` while the rows have 4 fields: fields are read by position;
//  - an interval whose start is after its end (gt_HuPBA_seqs28: `5, 3, 468, 211`): the row is
//    rejected with a warning naming file and line; swapping would label 211-468, which the data
//    contradicts (the arm is down after 211). Since that gesture's truth in that sequence is then
//    unknown, the sequence is left out of that gesture's scores (`unscored`): neither a hit, a
//    miss nor a false positive can be counted against an unknown label. LoadDataset gives such
//    a HuPBA sequence no other activity either (its unlabelled stretches may hold the gesture).
// Anything else malformed is an error naming file and line.
Status ReadHr2iGroundTruth(const std::string& path, std::string* subject,
                           std::vector<Interval>* labels, std::vector<std::string>* warnings,
                           std::array<bool, kGestureCount>* unscored = nullptr);

// Loads every sequence of a dataset folder (recognised by its layout).
Status LoadDataset(const std::string& dir, Dataset* out);

}  // namespace deixis::ingest
