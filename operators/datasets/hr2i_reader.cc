#include "operators/datasets/hr2i_reader.h"

#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace deixis::ingest {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

// Splits on `sep`, trimming each field; a trailing empty field (the files end rows with ", ") is
// dropped.
void Split(std::string_view line, char sep, std::vector<std::string_view>* out) {
  out->clear();
  size_t start = 0;
  for (;;) {
    size_t p = line.find(sep, start);
    out->push_back(Trim(line.substr(start, p == std::string_view::npos ? p : p - start)));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  if (!out->empty() && out->back().empty()) out->pop_back();
}

void Tokens(std::string_view field, std::vector<std::string_view>* out) {
  out->clear();
  size_t i = 0;
  while (i < field.size()) {
    while (i < field.size() && field[i] == ' ') ++i;
    size_t j = i;
    while (j < field.size() && field[j] != ' ') ++j;
    if (j > i) out->push_back(field.substr(i, j - i));
    i = j;
  }
}

template <typename T>
bool Parse(std::string_view s, T* v) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

struct LineReader {
  explicit LineReader(const std::string& p) : path(p), in(p) {}
  bool Next() {
    if (!std::getline(in, line)) return false;
    ++number;
    return true;
  }
  Status Error(const std::string& what) const {
    return DataLoss(fmt::format("{}:{}: {}", path, number, what));
  }
  std::string path;
  std::ifstream in;
  std::string line;
  int number = 0;
};

// Both files start with "sep=, " and a header line.
Status SkipPreamble(LineReader& r, std::string_view first_header_field) {
  if (!r.Next()) return r.Error("empty file");
  if (Trim(r.line).rfind("sep=", 0) != 0) return r.Error("expected the line `sep=, `");
  if (!r.Next()) return r.Error("missing header line");
  if (Trim(r.line).rfind(first_header_field, 0) != 0)
    return r.Error(fmt::format("expected a header starting with `{}`", first_header_field));
  return OkStatus();
}

constexpr int kSkeletonLead = 6;  // hand states, tracking state, tracking id

Status ReadSkeleton(const std::string& path, Recording* out) {
  LineReader r(path);
  if (!r.in) return NotFound(fmt::format("{}: cannot open", path));
  DEIXIS_RETURN_IF_ERROR(SkipPreamble(r, "LeftHandState"));
  std::vector<std::string_view> fields, tok;
  while (r.Next()) {
    if (Trim(r.line).empty()) continue;
    Split(r.line, ',', &fields);
    if (fields.size() < kSkeletonLead + kinect::kJointCount)
      return r.Error(fmt::format("{} fields, expected at least {} (6 body fields and 25 joints)",
                                 fields.size(), kSkeletonLead + kinect::kJointCount));
    BodySample s;
    int tracking_state = 0;
    if (!Parse(fields[4], &tracking_state)) return r.Error("TrackingState is not an integer");
    if (!Parse(fields[5], &s.body_id)) return r.Error("TrackingID is not an integer");
    s.skeleton.tracked = tracking_state != 0;
    for (int j = 0; j < kinect::kJointCount; ++j) {
      Tokens(fields[kSkeletonLead + j], &tok);
      int type = -1, state = -1;
      float x, y, z;
      if (tok.size() != 5 || !Parse(tok[0], &type) || !Parse(tok[1], &x) || !Parse(tok[2], &y) ||
          !Parse(tok[3], &z) || !Parse(tok[4], &state))
        return r.Error(fmt::format("Joint{} is `{}`, expected `<type> <x> <y> <z> <state>`", j,
                                   fields[kSkeletonLead + j]));
      if (type != j) return r.Error(fmt::format("Joint{} has joint type {}", j, type));
      if (state < 0 || state > 2)
        return r.Error(fmt::format("Joint{} has tracking state {}", j, state));
      s.skeleton.joint[j] = {x, y, z};
      s.skeleton.tracking[j] = static_cast<kinect::Tracking>(state);
      // NaN, infinite or absurd coordinates (from_chars reads "nan" and "inf") are a joint the
      // sensor did not see, not a position: every consumer skips untracked joints.
      if (!kinect::Measurable(s.skeleton.joint[j])) {
        s.skeleton.joint[j].setConstant(std::numeric_limits<float>::quiet_NaN());
        s.skeleton.tracking[j] = kinect::Tracking::kNotTracked;
      }
    }
    out->frames.push_back(s);
  }
  if (out->frames.empty()) return DataLoss(fmt::format("{}: no data rows", path));
  return OkStatus();
}

constexpr int kFaceRotationField = 7;

Status ReadFaces(const std::string& path, Recording* out) {
  LineReader r(path);
  if (!r.in) return NotFound(fmt::format("{}: cannot open", path));
  DEIXIS_RETURN_IF_ERROR(SkipPreamble(r, "InInfraredSpace"));
  std::vector<std::string_view> fields, tok;
  size_t row = 0;
  while (r.Next()) {
    if (Trim(r.line).empty()) continue;
    if (row >= out->frames.size())
      return r.Error(fmt::format("more face rows than the {} skeleton rows", out->frames.size()));
    Split(r.line, ',', &fields);
    if (fields.size() <= kFaceRotationField)
      return r.Error(
          fmt::format("{} fields, expected at least {}", fields.size(), kFaceRotationField + 1));
    Tokens(fields[kFaceRotationField], &tok);
    float q[4];
    if (tok.size() != 4 || !Parse(tok[0], &q[0]) || !Parse(tok[1], &q[1]) ||
        !Parse(tok[2], &q[2]) || !Parse(tok[3], &q[3]))
      return r.Error(fmt::format("FaceRotation is `{}`, expected `<x> <y> <z> <w>`",
                                 fields[kFaceRotationField]));
    out->frames[row].face = kinect::FaceAnglesFromQuaternion(q[0], q[1], q[2], q[3]);
    ++row;
  }
  if (row != out->frames.size())
    return DataLoss(fmt::format("{}: {} face rows for {} skeleton rows (they must be row-aligned)",
                                path, row, out->frames.size()));
  out->has_faces = true;
  return OkStatus();
}

}  // namespace

Status ReadHr2iRecording(const std::string& skeleton_csv, Recording* out) {
  *out = Recording{};
  out->path = skeleton_csv;
  DEIXIS_RETURN_IF_ERROR(ReadSkeleton(skeleton_csv, out));
  namespace fs = std::filesystem;
  fs::path p(skeleton_csv);
  fs::path faces = p.parent_path() / (p.stem().string() + "_faces.csv");
  std::error_code ec;
  if (fs::exists(faces, ec)) DEIXIS_RETURN_IF_ERROR(ReadFaces(faces.string(), out));
  return OkStatus();
}

}  // namespace deixis::ingest
