#include "operators/datasets/datasets.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "operators/datasets/kinect_v1_readers.h"

namespace deixis::ingest {

const char* GestureName(Gesture g) {
  switch (g) {
    case Gesture::kWave:
      return "wave";
    case Gesture::kNod:
      return "nod";
    case Gesture::kNegate:
      return "negate";
    case Gesture::kPointAt:
      return "point_at";
  }
  return "?";
}

namespace {

std::vector<std::string> SplitTrim(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    size_t a = f.find_first_not_of(" \t\r"), b = f.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
  }
  while (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

bool ToInt(const std::string& s, int* v) {
  try {
    size_t used = 0;
    *v = std::stoi(s, &used);
    return used == s.size();
  } catch (...) {
    return false;
  }
}

}  // namespace

Status ReadHr2iGroundTruth(const std::string& path, std::string* subject,
                           std::vector<Interval>* labels, std::vector<std::string>* warnings,
                           std::array<bool, kGestureCount>* unscored) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("{}: cannot open", path));
  std::string line;
  int n = 0;
  auto error = [&](const std::string& what) {
    return DataLoss(fmt::format("{}:{}: {}", path, n, what));
  };
  if (!std::getline(in, line) || (++n, line.rfind("sep=", 0) != 0))
    return error("expected `sep=, `");
  if (!std::getline(in, line)) return error("missing header");
  ++n;
  const std::vector<std::string> header = SplitTrim(line);
  const bool header_has_user = !header.empty() && header[0] == "UserId";
  while (std::getline(in, line)) {
    ++n;
    std::vector<std::string> f = SplitTrim(line);
    if (f.empty()) continue;
    if (f.size() != 4 && f.size() != 3)
      return error(
          fmt::format("{} fields, expected UserId, GestureType, FirstFrame, LastFrame", f.size()));
    if (f.size() == 4 && !header_has_user && warnings != nullptr && n == 3)
      warnings->push_back(
          fmt::format("{}:2: the header lacks UserId but the rows have 4 fields; "
                      "read by position (UserId first)",
                      path));
    const size_t o = f.size() == 4 ? 1 : 0;
    int type, first, last;
    if (!ToInt(f[o], &type) || !ToInt(f[o + 1], &first) || !ToInt(f[o + 2], &last))
      return error(fmt::format("`{}` is not three integers", line));
    if (o == 1 && subject != nullptr) *subject = f[0];
    if (type == -1) continue;
    if (type < 0 || type > 3) return error(fmt::format("unknown GestureType {}", type));
    if (first < 1 || last < 1) return error("frames count from 1");
    if (first > last) {
      if (warnings != nullptr)
        warnings->push_back(
            fmt::format("{}:{}: {} interval {}-{} starts after it ends: rejected; "
                        "this sequence is left out of the {} scores",
                        path, n, GestureName(static_cast<Gesture>(type)), first, last,
                        GestureName(static_cast<Gesture>(type))));
      if (unscored != nullptr) (*unscored)[type] = true;
      continue;
    }
    labels->push_back({static_cast<Gesture>(type), first - 1, last - 1});
  }
  return OkStatus();
}

namespace {

namespace fs = std::filesystem;

// actionLabel.txt: blocks of `sSS_eEE` then `<action>: <start> <end>` lines (frame numbers).
// `NaN NaN` (an action that was not performed: s10_e01's carry) is skipped; anything else that is
// not two frame numbers is an error.
struct UtAction {
  std::string action;
  int begin, end;
};
Status ReadUtLabels(const std::string& path, std::map<std::string, std::vector<UtAction>>* blocks) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("{}: cannot open", path));
  std::string line, block;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ss(line);
    std::string first;
    if (!(ss >> first)) continue;
    if (first.back() != ':') {
      block = first;
      continue;
    }
    std::string a, b;
    ss >> a >> b;
    if (a == "NaN" && b == "NaN") continue;
    int s0, s1;
    if (!ToInt(a, &s0) || !ToInt(b, &s1))
      return DataLoss(
          fmt::format("{}:{}: {} interval `{} {}` is not two frame numbers", path, n, first, a, b));
    if (block.empty())
      return DataLoss(fmt::format("{}:{}: a label before any `sSS_eEE` line", path, n));
    (*blocks)[block].push_back({first.substr(0, first.size() - 1), s0, s1});
  }
  return OkStatus();
}

// The files of `dir` whose names match `re`, sorted by name, with their match groups.
std::vector<std::pair<fs::path, std::vector<std::string>>> Matching(const std::string& dir,
                                                                    const std::regex& re) {
  std::vector<std::pair<fs::path, std::vector<std::string>>> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, m, re)) continue;
    std::vector<std::string> groups;
    for (size_t g = 0; g < m.size(); ++g) groups.push_back(m[g].str());
    out.push_back({e.path(), groups});
  }
  std::sort(out.begin(), out.end());
  return out;
}

Status LoadUtKinect(const std::string& dir, Dataset* out) {
  std::map<std::string, std::vector<UtAction>> blocks;
  DEIXIS_RETURN_IF_ERROR(ReadUtLabels(dir + "/actionLabel.txt", &blocks));
  for (const auto& [f, m] : Matching(dir, std::regex("joints_(s[0-9]+)_(e[0-9]+)\\.txt"))) {
    Sequence s;
    s.dataset = "utkinect";
    s.name = m[1] + "_" + m[2];
    s.subject = "utkinect/" + m[1];
    int first = 0;
    DEIXIS_RETURN_IF_ERROR(ReadUtKinectJoints(f.string(), &s.recording, &first));
    auto it = blocks.find(s.name);
    if (it == blocks.end())
      return NotFound(fmt::format("{}/actionLabel.txt: no labels for {}", dir, s.name));
    const int n = static_cast<int>(s.recording.frames.size());
    bool wave = false;
    for (const UtAction& a : it->second) {
      // The recording's frame k is the dataset's frame number first + k (ReadUtKinectJoints).
      const int b = std::clamp(a.begin - first, 0, n - 1), e = std::clamp(a.end - first, 0, n - 1);
      if (a.action == "waveHands") {
        s.labels.push_back({Gesture::kWave, b, e});
        wave = true;
      } else {
        s.other_activity.push_back({b, e});
      }
    }
    if (!wave)
      return NotFound(fmt::format("{}/actionLabel.txt: no waveHands interval for {}", dir, s.name));
    s.unscored = {false, true, true, true};
    out->sequences.push_back(std::move(s));
  }
  return OkStatus();
}

Status LoadTestSequences(const std::string& dir, Dataset* out) {
  const std::regex re("TestSequence([0-9]+)\\.csv");
  std::vector<std::pair<int, fs::path>> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, re)) files.push_back({std::stoi(m[1].str()), e.path()});
  }
  std::sort(files.begin(), files.end());
  for (const auto& [num, f] : files) {
    Sequence s;
    s.dataset = "hr2i_test";
    s.name = f.stem().string();
    s.subject = "hr2i_test/" + s.name;
    // The thesis (§5.1): "7 skeletal sequences of 3 different users", not saying which. The
    // bodies say it: the median head-to-lower-foot height is 1.55 m in sequences 0 and 1 (1.548,
    // 1.551), 1.52 m in 2 and 3 (1.516 both), 1.59 m in 4-6 (1.595, 1.591, 1.592), and the hip
    // width 15-16, 22 and 15 cm (Hr2iReader.TestSequencesAreGroupedByTheirUsersBodies re-derives
    // both from the recordings). Three groups for three users: a fold leaves out a user's
    // sequences together, and its training keeps the other two users' (until 2026-12-22 the seven
    // were one fold, sequences 0 and 1 being less alike in their leg bones; their heights agree to
    // 3 mm). A sequence beyond the seven is put with none of them: its own fold, with every
    // unknown one.
    static constexpr const char* kUser[] = {"a", "a", "b", "b", "c", "c", "c"};
    s.fold =
        num >= 0 && num < 7 ? std::string("hr2i_test/user_") + kUser[num] : "hr2i_test/unknown";
    DEIXIS_RETURN_IF_ERROR(ReadHr2iRecording(f.string(), &s.recording));
    const std::string gt = (fs::path(dir) / fmt::format("gt_testseq{}.csv", num)).string();
    std::ifstream in(gt);
    if (!in) return NotFound(fmt::format("{}: cannot open (the labels of {})", gt, s.name));
    std::string line;
    int n = 0;
    std::vector<Interval> raw;
    while (std::getline(in, line)) {
      ++n;
      if (n <= 2) continue;  // sep=, and the header
      std::vector<std::string> fld = SplitTrim(line);
      if (fld.empty()) continue;
      int type, first, last;
      if (fld.size() != 3 || !ToInt(fld[0], &type) || !ToInt(fld[1], &first) ||
          !ToInt(fld[2], &last))
        return DataLoss(fmt::format("{}:{}: expected GestureType, FirstFrame, LastFrame", gt, n));
      if (type != 0 && type != 1)
        return DataLoss(fmt::format("{}:{}: GestureType {} (0 wave, 1 point_at)", gt, n, type));
      if (first > last)
        return DataLoss(
            fmt::format("{}:{}: interval {}-{} starts after it ends", gt, n, first, last));
      raw.push_back({type == 0 ? Gesture::kWave : Gesture::kPointAt, first - 1, last - 1});
    }
    std::sort(raw.begin(), raw.end(),
              [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
    for (const Interval& iv : raw) {
      Interval* prev = nullptr;
      for (auto& l : s.labels)
        if (l.gesture == iv.gesture) prev = &l;
      if (prev != nullptr && iv.begin - prev->end <= 10) {
        prev->end = std::max(prev->end, iv.end);
      } else {
        s.labels.push_back(iv);
      }
    }
    s.unscored = {false, true, true, false};
    out->sequences.push_back(std::move(s));
  }
  if (out->sequences.empty()) return NotFound(fmt::format("{}: no TestSequenceN.csv", dir));
  return OkStatus();
}

Status LoadMsr(const std::string& dir, Dataset* out) {
  for (const auto& [f, m] :
       Matching(dir, std::regex("a([0-9]+)_(s[0-9]+)_(e[0-9]+)_skeleton3D\\.txt"))) {
    Sequence s;
    s.dataset = "msr";
    s.name = f.stem().string();
    s.subject = "msr/" + m[2];
    s.clip = true;
    DEIXIS_RETURN_IF_ERROR(ReadMsrAction3D(f.string(), &s.recording));
    const int action = std::stoi(m[1]);
    const int last = static_cast<int>(s.recording.frames.size()) - 1;
    if (action == 1 || action == 2 || action == 11)
      s.labels.push_back({Gesture::kWave, 0, last});
    else
      s.other_activity.push_back({0, last});
    s.unscored = {false, true, true, true};
    out->sequences.push_back(std::move(s));
  }
  return OkStatus();
}

}  // namespace

Status LoadDataset(const std::string& dir, Dataset* out) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return NotFound(fmt::format("{}: not a folder", dir));
  if (fs::exists(fs::path(dir) / "actionLabel.txt", ec)) return LoadUtKinect(dir, out);
  if (fs::exists(fs::path(dir) / "gt_testseq0.csv", ec)) return LoadTestSequences(dir, out);
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find("_skeleton3D.txt") != std::string::npos)
      return LoadMsr(dir, out);
  const std::regex seq_re("HuPBA_seqs([0-9]+)\\.csv");  // the hr2i_hupba layout
  std::vector<std::pair<int, fs::path>> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, seq_re)) found.push_back({std::stoi(m[1]), e.path()});
  }
  if (found.empty())
    return NotFound(
        fmt::format("{}: no dataset recognised (hr2i_hupba, utkinect_action3d or "
                    "msr_action3d layout)",
                    dir));
  std::sort(found.begin(), found.end());
  for (const auto& [num, path] : found) {
    Sequence s;
    s.name = path.stem().string();
    DEIXIS_RETURN_IF_ERROR(ReadHr2iRecording(path.string(), &s.recording));
    const fs::path gt = path.parent_path() / "GT" / ("gt_" + s.name + ".csv");
    if (!fs::exists(gt, ec))
      return NotFound(fmt::format("{}: no ground truth for {}", gt.string(), s.name));
    DEIXIS_RETURN_IF_ERROR(
        ReadHr2iGroundTruth(gt.string(), &s.subject, &s.labels, &out->warnings, &s.unscored));
    if (s.subject.empty()) s.subject = s.name;
    s.subject = "hupba/" + s.subject;
    s.dataset = "hupba";
    const int frames = static_cast<int>(s.recording.frames.size());
    for (const Interval& iv : s.labels)
      if (iv.end >= frames)
        return DataLoss(
            fmt::format("{}: a {} label ends at frame {} but the sequence has {} frames",
                        gt.string(), GestureName(iv.gesture), iv.end + 1, frames));
    // The unlabelled stretches: the user is in view doing something other than the four gestures
    // (standing, walking in, talking). A second either side of every label is left out, since the
    // labels' boundaries are not that exact. Not where a label was rejected as broken (the reader's
    // `unscored`): that gesture's truth is unknown, and an unlabelled stretch may hold it.
    // gt_HuPBA_seqs28's point, `468, 211`, is at 168-211 by the joints (the arm held out there,
    // down after 211), and until 2026-12-22 the point found there counted as a false point.
    const bool truth_known =
        std::find(s.unscored.begin(), s.unscored.end(), true) == s.unscored.end();
    if (truth_known) {
      std::vector<Interval> sorted = s.labels;
      std::sort(sorted.begin(), sorted.end(),
                [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
      int from = 0;
      constexpr int kMargin = 30;
      for (const Interval& iv : sorted) {
        if (iv.begin - kMargin - 1 >= from + kMargin)
          s.other_activity.push_back({from, iv.begin - kMargin - 1});
        from = std::max(from, iv.end + kMargin + 1);
      }
      if (frames - 1 >= from) s.other_activity.push_back({from, frames - 1});
    }
    out->sequences.push_back(std::move(s));
  }
  return OkStatus();
}

}  // namespace deixis::ingest
