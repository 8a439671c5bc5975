#include "graph/viz/visualize.h"

#include <fmt/format.h>

#include <cmath>

#include "foxglove/FrameTransform_generated.h"
#include "foxglove/PointCloud_generated.h"
#include "foxglove/SceneUpdate_generated.h"
#include "messages/messages.h"

namespace deixis::viz {

namespace {

namespace fg = foxglove;
using flatbuffers::FlatBufferBuilder;
using flatbuffers::Offset;

constexpr const char* kFrame = "kinect";

fg::Time TimeOf(int64_t ns) {
  if (ns < 0) ns = 0;
  return fg::Time(static_cast<uint32_t>(ns / 1'000'000'000),
                  static_cast<uint32_t>(ns % 1'000'000'000));
}
Offset<fg::Vector3> V3(FlatBufferBuilder& b, double x, double y, double z) {
  return fg::CreateVector3(b, x, y, z);
}
Offset<fg::Point3> P3(FlatBufferBuilder& b, const msg::Vec3& v) {
  return fg::CreatePoint3(b, v.x(), v.y(), v.z());
}
Offset<fg::Color> Rgba(FlatBufferBuilder& b, double r, double g, double bl, double a) {
  return fg::CreateColor(b, r, g, bl, a);
}
Offset<fg::Pose> PoseAt(FlatBufferBuilder& b, double x, double y, double z, double qx = 0,
                        double qy = 0, double qz = 0, double qw = 1) {
  return fg::CreatePose(b, V3(b, x, y, z), fg::CreateQuaternion(b, qx, qy, qz, qw));
}
Offset<fg::SpherePrimitive> Sphere(FlatBufferBuilder& b, const msg::Vec3& at, double d,
                                   Offset<fg::Color> c) {
  return fg::CreateSpherePrimitive(b, PoseAt(b, at.x(), at.y(), at.z()), V3(b, d, d, d), c);
}

// One entity replacing the previous one of the same id; gone after `lifetime_s` without news.
std::vector<uint8_t> Scene(FlatBufferBuilder& b, int64_t ns, const char* id, double lifetime_s,
                           const std::vector<Offset<fg::SpherePrimitive>>& spheres,
                           const std::vector<Offset<fg::LinePrimitive>>& lines,
                           const std::vector<Offset<fg::CubePrimitive>>& cubes = {},
                           const std::vector<Offset<fg::TextPrimitive>>& texts = {}) {
  const fg::Time t = TimeOf(ns);
  const fg::Duration life(static_cast<int32_t>(lifetime_s),
                          static_cast<int32_t>(std::fmod(lifetime_s, 1.0) * 1e9));
  auto e = fg::CreateSceneEntity(b, &t, b.CreateString(kFrame), b.CreateString(id),
                                 lifetime_s > 0 ? &life : nullptr, false, 0, 0,
                                 b.CreateVector(cubes), b.CreateVector(spheres), 0,
                                 b.CreateVector(lines), 0, b.CreateVector(texts));
  b.Finish(fg::CreateSceneUpdate(b, 0, b.CreateVector(std::vector{e})));
  return {b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize()};
}

// The rotation taking +z to `n` (unit), as a quaternion (x, y, z, w).
std::array<double, 4> RotationFromZ(double nx, double ny, double nz) {
  const double w = 1 + nz;
  if (w < 1e-9) return {1, 0, 0, 0};  // n = -z: half a turn about x
  const double qx = -ny, qy = nx, norm = std::sqrt(qx * qx + qy * qy + w * w);
  return {qx / norm, qy / norm, 0, w / norm};
}

// Kinect v2 bones (joint index pairs).
constexpr int kBones[][2] = {{0, 1},   {1, 20},  {20, 2},  {2, 3},   {20, 4},  {4, 5},
                             {5, 6},   {6, 7},   {7, 21},  {6, 22},  {20, 8},  {8, 9},
                             {9, 10},  {10, 11}, {11, 23}, {10, 24}, {0, 12},  {12, 13},
                             {13, 14}, {14, 15}, {0, 16},  {16, 17}, {17, 18}, {18, 19}};

}  // namespace

bool FoxgloveScene::Schema(const std::string& name, std::vector<uint8_t>* bfbs) const {
  const std::string prefix = "foxglove.";
  if (name.rfind(prefix, 0) != 0) return false;
  const uint8_t* data = nullptr;
  size_t size = 0;
  if (!FoxgloveSchema(name.substr(prefix.size()), &data, &size)) return false;
  bfbs->assign(data, data + size);
  return true;
}

void FoxgloveScene::Derive(std::string_view type, const uint8_t* data, int64_t ns,
                           std::vector<Out>* out) {
  // The sensor's frame in a z-up world (a quarter turn about x), now and then for late joiners.
  if (ns - last_tf_ns_ >= 1'000'000'000 || last_tf_ns_ == INT64_MIN) {
    last_tf_ns_ = ns;
    FlatBufferBuilder b;
    const fg::Time t = TimeOf(ns);
    b.Finish(fg::CreateFrameTransform(
        b, &t, b.CreateString("world"), b.CreateString(kFrame), V3(b, 0, 0, 0.7),
        fg::CreateQuaternion(b, std::sqrt(0.5), 0, 0, std::sqrt(0.5))));
    out->push_back({"/tf",
                    "foxglove.FrameTransform",
                    {b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize()}});
  }
  FlatBufferBuilder b(4096);
  if (type == "BodyFrame") {
    const auto* f = flatbuffers::GetRoot<msg::BodyFrame>(data);
    if (f->joints() == nullptr || f->joints()->size() < 25 || !f->tracked()) return;
    std::vector<Offset<fg::SpherePrimitive>> joints;
    std::vector<Offset<fg::Point3>> pts;
    for (const auto* j : *f->joints())
      if (j->state() != msg::TrackingState::NotTracked)
        joints.push_back(
            Sphere(b, msg::Vec3(j->x(), j->y(), j->z()), 0.04, Rgba(b, 0.2, 0.8, 0.3, 1)));
    for (const auto& bone : kBones) {
      const auto* a = f->joints()->Get(bone[0]);
      const auto* c = f->joints()->Get(bone[1]);
      pts.push_back(P3(b, msg::Vec3(a->x(), a->y(), a->z())));
      pts.push_back(P3(b, msg::Vec3(c->x(), c->y(), c->z())));
    }
    auto line = fg::CreateLinePrimitive(b, fg::LineType::LINE_LIST, PoseAt(b, 0, 0, 0), 0.02, false,
                                        b.CreateVector(pts), Rgba(b, 0.9, 0.9, 0.9, 1));
    out->push_back(
        {"/viz/skeleton", "foxglove.SceneUpdate", Scene(b, ns, "body", 0.2, joints, {line})});
  } else if (type == "FloorPlane") {
    const auto* f = flatbuffers::GetRoot<msg::FloorPlane>(data);
    const double nx = f->a(), ny = f->b(), nz = f->c(), d = f->d();
    if (!(std::fabs(nx) + std::fabs(ny) + std::fabs(nz) > 0)) return;
    const auto q = RotationFromZ(nx, ny, nz);
    // The square's centre: the plane's point 3 m ahead of the sensor.
    const double z0 = 3.0, y0 = std::fabs(ny) > 1e-6 ? -(d + nz * z0) / ny : 0;
    auto cube = fg::CreateCubePrimitive(b, PoseAt(b, 0, y0, z0, q[0], q[1], q[2], q[3]),
                                        V3(b, 4, 4, 0.005), Rgba(b, 0.5, 0.5, 0.6, 0.4));
    out->push_back(
        {"/viz/floor", "foxglove.SceneUpdate", Scene(b, ns, "floor", 0, {}, {}, {cube})});
  } else if (type == "PointingTarget") {
    const auto* p = flatbuffers::GetRoot<msg::PointingTarget>(data);
    if (p->status() != msg::PointingStatus::Ok || p->target() == nullptr || p->hand() == nullptr)
      return;
    std::vector<Offset<fg::Point3>> pts = {P3(b, *p->hand()), P3(b, *p->target())};
    auto ray = fg::CreateLinePrimitive(b, fg::LineType::LINE_STRIP, PoseAt(b, 0, 0, 0), 0.015,
                                       false, b.CreateVector(pts), Rgba(b, 1, 0.3, 0.1, 1));
    auto at = Sphere(b, *p->target(), 0.08, Rgba(b, 1, 0.2, 0.1, 1));
    out->push_back(
        {"/viz/pointing", "foxglove.SceneUpdate", Scene(b, ns, "pointing", 0, {at}, {ray})});
  } else if (type == "ObjectCandidates") {
    const auto* o = flatbuffers::GetRoot<msg::ObjectCandidates>(data);
    std::vector<Offset<fg::LinePrimitive>> lines;
    std::vector<Offset<fg::CubePrimitive>> boxes;
    std::vector<Offset<fg::TextPrimitive>> texts;
    if (o->target() != nullptr) {  // the search circle
      std::vector<Offset<fg::Point3>> circle;
      for (int k = 0; k < 48; ++k) {
        const double a = 2 * M_PI * k / 48;
        circle.push_back(fg::CreatePoint3(b, o->target()->x() + o->radius() * std::cos(a),
                                          o->target()->y(),
                                          o->target()->z() + o->radius() * std::sin(a)));
      }
      lines.push_back(fg::CreateLinePrimitive(b, fg::LineType::LINE_LOOP, PoseAt(b, 0, 0, 0), 0.01,
                                              false, b.CreateVector(circle),
                                              Rgba(b, 1, 0.8, 0.2, 1)));
    }
    if (o->candidates() != nullptr) {
      int i = 0;
      for (const auto* c : *o->candidates()) {
        if (c->hull() != nullptr && c->hull()->size() >= 2) {
          std::vector<Offset<fg::Point3>> hull;
          for (const auto* p : *c->hull()) hull.push_back(P3(b, *p));
          lines.push_back(fg::CreateLinePrimitive(b, fg::LineType::LINE_LOOP, PoseAt(b, 0, 0, 0),
                                                  0.01, false, b.CreateVector(hull),
                                                  Rgba(b, 0.2, 0.6, 1, 1)));
        }
        if (c->bbox_min() != nullptr && c->bbox_max() != nullptr) {
          const auto *lo = c->bbox_min(), *hi = c->bbox_max();
          boxes.push_back(fg::CreateCubePrimitive(
              b,
              PoseAt(b, (lo->x() + hi->x()) / 2, (lo->y() + hi->y()) / 2, (lo->z() + hi->z()) / 2),
              V3(b, hi->x() - lo->x(), hi->y() - lo->y(), hi->z() - lo->z()),
              Rgba(b, 0.2, 0.6, 1, 0.3)));
        }
        if (c->centroid() != nullptr)
          texts.push_back(fg::CreateTextPrimitive(
              b, PoseAt(b, c->centroid()->x(), c->centroid()->y() + 0.25, c->centroid()->z()), true,
              14, true, Rgba(b, 1, 1, 1, 1),
              b.CreateString(fmt::format("candidate {} ({:.3f} m²)", i, c->hull_area()))));
        ++i;
      }
    }
    out->push_back({"/viz/objects", "foxglove.SceneUpdate",
                    Scene(b, ns, "objects", 0, {}, lines, boxes, texts)});
  } else if (type == "DepthFrame") {
    const auto* f = flatbuffers::GetRoot<msg::DepthFrame>(data);
    const auto* k = f->intrinsics();
    const int w = static_cast<int>(f->width()), h = static_cast<int>(f->height());
    if (k == nullptr || f->depth_mm() == nullptr ||
        f->depth_mm()->size() != static_cast<size_t>(w) * h || !(k->fx() > 0))
      return;
    std::vector<float> xyz;
    xyz.reserve(static_cast<size_t>(w / 2 + 1) * (h / 2 + 1) * 3);
    for (int v = 0; v < h; v += 2)
      for (int u = 0; u < w; u += 2) {
        const uint16_t d = f->depth_mm()->Get(static_cast<flatbuffers::uoffset_t>(v * w + u));
        if (d == 0) continue;
        const float z = d * 0.001f;
        xyz.push_back((u - k->cx()) / k->fx() * z);
        xyz.push_back((k->cy() - v) / k->fy() * z);
        xyz.push_back(z);
      }
    auto bytes =
        b.CreateVector(reinterpret_cast<const uint8_t*>(xyz.data()), xyz.size() * sizeof(float));
    std::vector<Offset<fg::PackedElementField>> fields = {
        fg::CreatePackedElementField(b, b.CreateString("x"), 0, fg::NumericType::FLOAT32),
        fg::CreatePackedElementField(b, b.CreateString("y"), 4, fg::NumericType::FLOAT32),
        fg::CreatePackedElementField(b, b.CreateString("z"), 8, fg::NumericType::FLOAT32)};
    const fg::Time t = TimeOf(ns);
    b.Finish(fg::CreatePointCloud(b, &t, b.CreateString(kFrame), PoseAt(b, 0, 0, 0), 12,
                                  b.CreateVector(fields), bytes));
    out->push_back({"/viz/depth",
                    "foxglove.PointCloud",
                    {b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize()}});
  }
}

}  // namespace deixis::viz
