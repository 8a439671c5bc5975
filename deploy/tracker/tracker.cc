// The tracker bridge (deixis_tracker.h): a tracker's bodies and depth images as BodyFrame and
// DepthFrame messages on the system's DDS topics, through the same transport as deixis's own
// processes (graph/dds_transport.h) and the joint layouts of operators/body/joint_layouts.h.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "deploy/tracker/deixis_tracker.h"
#include "graph/dds_transport.h"
#include "messages/messages.h"
#include "operators/body/body_convert.h"
#include "operators/body/joint_layouts.h"

namespace dds = deixis::graph::dds;
namespace kinect = deixis::kinect;
namespace msg = deixis::msg;

struct deixis_tracker {
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Writer> body, depth;
  std::string body_topic, depth_topic;
  std::mutex mu;
  uint64_t body_seq = 0, depth_seq = 0;
  uint32_t body_index = 0, depth_index = 0;
  flatbuffers::FlatBufferBuilder fbb{4096};
};

namespace {

void SetError(char* error, size_t size, const std::string& what) {
  if (error == nullptr || size == 0) return;
  const size_t n = std::min(size - 1, what.size());
  std::memcpy(error, what.data(), n);
  error[n] = '\0';
}

// The host's steady clock: what deixis's live clock reads (the header's stamp and origin).
int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> SplitPeers(const char* peers) {
  std::vector<std::string> out;
  if (peers == nullptr) return out;
  std::string s(peers), cur;
  for (char c : s + ",") {
    if (c == ',' || c == ' ') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

}  // namespace

extern "C" {

void deixis_tracker_config_init(deixis_tracker_config* c) {
  if (c == nullptr) return;
  *c = deixis_tracker_config{};
  c->shared_memory = 1;
}

deixis_tracker* deixis_tracker_open(const deixis_tracker_config* c, char* error,
                                    size_t error_size) {
  deixis_tracker_config defaults;
  deixis_tracker_config_init(&defaults);
  if (c == nullptr) c = &defaults;
  dds::Options o;
  o.domain = c->domain;
  o.system = c->system != nullptr && *c->system ? c->system : "deixis";
  o.address = c->address != nullptr && *c->address ? c->address : "127.0.0.1";
  o.peers = SplitPeers(c->peers);
  if (std::find(o.peers.begin(), o.peers.end(), o.address) == o.peers.end())
    o.peers.push_back(o.address);
  o.shared_memory = c->shared_memory != 0 && c->remote == 0;
  try {
    auto t = std::make_unique<deixis_tracker>();
    t->body_topic = c->body_topic != nullptr && *c->body_topic ? c->body_topic : "tracker.body";
    t->depth_topic =
        c->depth_topic != nullptr && *c->depth_topic ? c->depth_topic : "tracker.depth";
    std::string warning;
    if (auto st = dds::Participant::Create(o, &t->participant, &warning); !st.ok()) {
      SetError(error, error_size, "deixis tracker: " + st.message());
      return nullptr;
    }
    const bool remote = c->remote != 0;
    for (auto [topic, type, out] : {std::tuple{t->body_topic, "BodyFrame", &t->body},
                                    std::tuple{t->depth_topic, "DepthFrame", &t->depth}}) {
      if (auto st = t->participant->CreateWriter(topic, dds::MaxMessageBytes(type), out,
                                                 deixis::graph::TopicQos{}, nullptr, remote);
          !st.ok()) {
        SetError(error, error_size, "deixis tracker: " + st.message());
        return nullptr;
      }
    }
    return t.release();
  } catch (const std::exception& e) {  // nothing may cross the C boundary
    SetError(error, error_size, std::string("deixis tracker: ") + e.what());
    return nullptr;
  }
}

int deixis_tracker_wait_for_readers(deixis_tracker* t, int timeout_ms) {
  if (t == nullptr) return -1;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    if (t->body->MatchedReaders() > 0) return 1;
    if (std::chrono::steady_clock::now() >= end) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int deixis_tracker_publish_body(deixis_tracker* t, const deixis_body* b, char* error,
                                size_t error_size) {
  if (t == nullptr || b == nullptr) {
    SetError(error, error_size, "deixis tracker: no tracker or no body");
    return -1;
  }
  if (b->sensor_time_ns < 0) {
    SetError(error, error_size, "deixis tracker: sensor_time_ns must be >= 0");
    return -1;
  }
  kinect::Skeleton s;
  if (b->tracked) {
    auto st = kinect::SkeletonFromLayout(static_cast<kinect::Layout>(b->layout),
                                         static_cast<kinect::Axes>(b->axes), b->metres_per_unit,
                                         reinterpret_cast<const kinect::TrackerJoint*>(b->joints),
                                         b->joint_count, &s);
    if (!st.ok()) {
      SetError(error, error_size, "deixis tracker: " + st.message());
      return -1;
    }
  } else {
    for (int j = 0; j < kinect::kJointCount; ++j) {
      s.joint[j].setConstant(std::numeric_limits<float>::quiet_NaN());
      s.tracking[j] = kinect::Tracking::kNotTracked;
    }
  }
  kinect::FaceAngles face;
  if (b->face != nullptr && b->face->tracked && std::isfinite(b->face->pitch_deg) &&
      std::isfinite(b->face->yaw_deg) && std::isfinite(b->face->roll_deg))
    face = {true, b->face->pitch_deg, b->face->yaw_deg, b->face->roll_deg};
  std::lock_guard<std::mutex> lock(t->mu);
  auto& fbb = t->fbb;
  fbb.Clear();
  const int64_t now = SteadyNs();
  auto hdr = msg::CreateHeader(fbb, t->body_seq++, now, now);
  fbb.Finish(kinect::BodyFrameToMessage(fbb, hdr, t->body_index++, b->body_id, s, face,
                                        b->sensor_time_ns));
  if (auto st = t->body->Write(fbb.GetBufferPointer(), fbb.GetSize()); !st.ok()) {
    SetError(error, error_size, "deixis tracker: " + st.message());
    return -1;
  }
  return 0;
}

int deixis_tracker_publish_depth(deixis_tracker* t, int64_t sensor_time_ns, uint32_t width,
                                 uint32_t height, float fx, float fy, float cx, float cy,
                                 const uint16_t* depth_mm, char* error, size_t error_size) {
  if (t == nullptr || depth_mm == nullptr) {
    SetError(error, error_size, "deixis tracker: no tracker or no image");
    return -1;
  }
  if (sensor_time_ns < 0) {
    SetError(error, error_size, "deixis tracker: sensor_time_ns must be >= 0");
    return -1;
  }
  const size_t n = static_cast<size_t>(width) * height;
  // The envelope's class holds the image and the message around it.
  if (width == 0 || height == 0 || width > 65535 || height > 65535 ||
      n * 2 + 256 > dds::MaxMessageBytes("DepthFrame")) {
    SetError(error, error_size,
             fmt::format("deixis tracker: a {}x{} depth image does not fit a DepthFrame ({} bytes "
                         "at most)",
                         width, height, dds::MaxMessageBytes("DepthFrame")));
    return -1;
  }
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) &&
        std::isfinite(cy))) {
    SetError(error, error_size, "deixis tracker: intrinsics must be finite, focal lengths > 0");
    return -1;
  }
  std::lock_guard<std::mutex> lock(t->mu);
  flatbuffers::FlatBufferBuilder fbb(n * 2 + 512);
  auto data = fbb.CreateVector(depth_mm, n);
  const int64_t now = SteadyNs();
  auto hdr = msg::CreateHeader(fbb, t->depth_seq++, now, now);
  const msg::Intrinsics k(fx, fy, cx, cy);
  fbb.Finish(msg::CreateDepthFrame(fbb, hdr, t->depth_index++, static_cast<uint16_t>(width),
                                   static_cast<uint16_t>(height), &k, data, sensor_time_ns));
  if (auto st = t->depth->Write(fbb.GetBufferPointer(), fbb.GetSize()); !st.ok()) {
    SetError(error, error_size, "deixis tracker: " + st.message());
    return -1;
  }
  return 0;
}

void deixis_face_from_quaternion(float x, float y, float z, float w, deixis_face* out) {
  if (out == nullptr) return;
  const kinect::FaceAngles a = kinect::FaceAnglesFromQuaternion(x, y, z, w);
  *out = deixis_face{a.tracked ? 1 : 0, a.pitch, a.yaw, a.roll};
}

void deixis_tracker_close(deixis_tracker* t) { delete t; }

const char* deixis_tracker_version(void) { return "deixis tracker bridge 1"; }

}  // extern "C"
