#include "operators/datasets/kinect_v1_readers.h"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <sstream>

namespace deixis::ingest {
namespace {

using kinect::Joint;

// Kinect v1 SDK order (UTKinect) to v2 joints.
constexpr std::array<int, 20> kV1ToV2 = {
    Joint::kSpineBase,     Joint::kSpineMid,   Joint::kNeck,       Joint::kHead,
    Joint::kShoulderLeft,  Joint::kElbowLeft,  Joint::kWristLeft,  Joint::kHandLeft,
    Joint::kShoulderRight, Joint::kElbowRight, Joint::kWristRight, Joint::kHandRight,
    Joint::kHipLeft,       Joint::kKneeLeft,   Joint::kAnkleLeft,  Joint::kFootLeft,
    Joint::kHipRight,      Joint::kKneeRight,  Joint::kAnkleRight, Joint::kFootRight};

// MSR Action3D order (PROVENANCE) to v2 joints.
constexpr std::array<int, 20> kMsrToV2 = {
    Joint::kShoulderLeft, Joint::kShoulderRight, Joint::kNeck,       Joint::kSpineMid,
    Joint::kHipLeft,      Joint::kHipRight,      Joint::kSpineBase,  Joint::kElbowLeft,
    Joint::kElbowRight,   Joint::kWristLeft,     Joint::kWristRight, Joint::kHandLeft,
    Joint::kHandRight,    Joint::kKneeLeft,      Joint::kKneeRight,  Joint::kAnkleLeft,
    Joint::kAnkleRight,   Joint::kFootLeft,      Joint::kFootRight,  Joint::kHead};

BodySample FromV1(const std::array<Eigen::Vector3f, 20>& j, const std::array<int, 20>& map) {
  BodySample s;
  s.skeleton.tracked = true;
  for (int k = 0; k < kinect::kJointCount; ++k) {
    s.skeleton.joint[k].setConstant(std::numeric_limits<float>::quiet_NaN());
    s.skeleton.tracking[k] = kinect::Tracking::kNotTracked;
  }
  for (int k = 0; k < 20; ++k) {
    // An absurd or non-finite coordinate is a joint not seen (as the v2 reader does).
    if (!kinect::Measurable(j[k])) continue;
    s.skeleton.joint[map[k]] = j[k];
    s.skeleton.tracking[map[k]] = kinect::Tracking::kTracked;
  }
  s.skeleton.joint[Joint::kSpineShoulder] = s.skeleton.joint[Joint::kNeck];
  s.skeleton.tracking[Joint::kSpineShoulder] = s.skeleton.tracking[Joint::kNeck];
  return s;
}

std::array<Eigen::Vector3f, 20> Lerp(const std::array<Eigen::Vector3f, 20>& a,
                                     const std::array<Eigen::Vector3f, 20>& b, float t) {
  std::array<Eigen::Vector3f, 20> o;
  for (int k = 0; k < 20; ++k) o[k] = a[k] + t * (b[k] - a[k]);
  return o;
}

}  // namespace

Status ReadUtKinectJoints(const std::string& path, Recording* out, int* first_frame) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("{}: cannot open", path));
  std::vector<std::pair<int, std::array<Eigen::Vector3f, 20>>> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ss(line);
    double frame;
    if (!(ss >> frame)) continue;  // blank line
    std::array<Eigen::Vector3f, 20> j;
    for (int k = 0; k < 20; ++k) {
      float x, y, z;
      if (!(ss >> x >> y >> z))
        return DataLoss(fmt::format("{}:{}: expected a frame number and 60 coordinates", path, n));
      j[k] = {x, y, z};
    }
    if (!(frame >= 0 && frame <= 1e8))
      return DataLoss(fmt::format("{}:{}: frame number {} is not a frame number", path, n, frame));
    const int f = static_cast<int>(frame);
    if (!rows.empty() && f < rows.back().first)
      return DataLoss(
          fmt::format("{}:{}: frame number {} after {}", path, n, f, rows.back().first));
    if (!rows.empty() && f == rows.back().first) {
      rows.back().second = j;  // a repeated frame number: the last row wins
    } else {
      rows.push_back({f, j});
    }
  }
  if (rows.size() < 2) return DataLoss(fmt::format("{}: fewer than two frames", path));
  *out = Recording{};
  out->path = path;
  *first_frame = rows.front().first;
  for (size_t r = 0; r + 1 < rows.size(); ++r) {
    const int a = rows[r].first, b = rows[r + 1].first;
    for (int f = a; f < b; ++f)
      out->frames.push_back(
          FromV1(Lerp(rows[r].second, rows[r + 1].second, float(f - a) / float(b - a)), kV1ToV2));
  }
  out->frames.push_back(FromV1(rows.back().second, kV1ToV2));
  return OkStatus();
}

Status ReadMsrAction3D(const std::string& path, Recording* out) {
  std::ifstream in(path);
  if (!in) return NotFound(fmt::format("{}: cannot open", path));
  std::vector<std::array<Eigen::Vector3f, 20>> frames;
  std::array<Eigen::Vector3f, 20> cur;
  std::string line;
  int n = 0, k = 0;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ss(line);
    float x, y, z, c;
    if (!(ss >> x >> y >> z >> c)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      return DataLoss(fmt::format("{}:{}: expected `x y z c`", path, n));
    }
    cur[k++] = {x, y, z};
    if (k == 20) {
      frames.push_back(cur);
      k = 0;
    }
  }
  if (k != 0)
    return DataLoss(fmt::format("{}: {} lines is not a whole number of 20-joint frames", path, n));
  if (frames.empty()) return DataLoss(fmt::format("{}: no frames", path));
  *out = Recording{};
  out->path = path;
  for (size_t i = 0; i < frames.size(); ++i) {
    out->frames.push_back(FromV1(frames[i], kMsrToV2));
    if (i + 1 < frames.size())
      out->frames.push_back(FromV1(Lerp(frames[i], frames[i + 1], 0.5f), kMsrToV2));
  }
  return OkStatus();
}

}  // namespace deixis::ingest
