#include "operators/cluster_segmenter/cluster_segmenter.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "graph/options.h"
#include "graph/registry.h"

namespace deixis::ops {

namespace {
using Options = ClusterSegmenter::Options;
const graph::OptionsSpec<Options>& Spec() {
  static const auto* s =
      &(new graph::OptionsSpec<Options>())
           ->Int("calibration_stride", &Options::calibration_stride, 1, 16, "pixels",
                 "use every n-th pixel for the floor calibration")
           .Double("ransac_threshold_m", &Options::ransac_threshold_m, 0.001, 0.2, "m",
                   "floor inlier distance")
           .Double("max_tilt_deg", &Options::max_tilt_deg, 1, 60, "deg",
                   "largest angle between the floor normal and the sensor's y axis")
           .Int("refine_every", &Options::refine_every, 0, 100000, "frames",
                "re-fit the floor near the reference this often (0: never)")
           .String("floor_points", &Options::floor_points, {},
                   "fallback: three floor points `x,y,z; x,y,z; x,y,z` (m, camera space)")
           .Double("radius_m", &Options::radius_m, 0.05, 5, "m",
                   "r: objects are searched within this distance of the target")
           .String(
               "method", &Options::method, {"organized", "euclidean"},
               "organized: boundaries on the depth grid separate touching objects; euclidean: the "
               "paper's clustering")
           .Double("concave_deg", &Options::concave_deg, 1, 90, "deg",
                   "organized: a concave crease sharper than this separates two objects")
           .Int("average_frames", &Options::average_frames, 1, 64, "frames",
                "organized: segment the mean of up to this many depth frames in which a pixel kept "
                "still (1: the last frame)")
           .Double("depth_noise_m", &Options::depth_noise_m, 0.0001, 0.05, "m",
                   "the sensor's depth noise (one deviation) at 1 m, growing as z² (1.5 mm: the "
                   "simulator's)")
           .Double("cluster_tolerance_m", &Options::cluster_tolerance_m, 0.002, 0.5, "m",
                   "d_th of Euclidean cluster extraction (method euclidean)")
           .Double("min_height_m", &Options::min_height_m, 0, 0.5, "m",
                   "points closer than this to the floor are floor")
           .Double("voxel_m", &Options::voxel_m, 0, 0.1, "m",
                   "cluster on a voxel grid of this edge (0: every point)")
           .Int("min_cluster_points", &Options::min_cluster_points, 1, 1000000, "points",
                "smaller clusters are noise")
           .Int("max_cluster_points", &Options::max_cluster_points, 1, 10000000, "points",
                "larger clusters are not objects");
  return *s;
}
}  // namespace

graph::Contract ClusterSegmenter::GetContract() {
  return graph::ContractBuilder(
             "cluster_segmenter",
             "paper 2.1.4-2.1.5: floor calibration and the objects near the pointed location")
      .In(kDepth)
      .In(kTarget)
      .Out(kFloor)
      .Out(kObjects)
      .Options(Spec())
      .Build();
}

namespace {
std::optional<seg::Plane> ParseThreePoints(const std::string& text, std::string* error) {
  if (text.empty()) return std::nullopt;
  std::vector<Eigen::Vector3f> p;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    float x, y, z;
    if (std::sscanf(item.c_str(), " %f , %f , %f", &x, &y, &z) != 3) {
      *error = fmt::format("floor_points: `{}` is not `x,y,z`", item);
      return std::nullopt;
    }
    p.emplace_back(x, y, z);
  }
  if (p.size() != 3) {
    *error = fmt::format("floor_points: {} points given, three needed", p.size());
    return std::nullopt;
  }
  auto plane = seg::PlaneFromPoints(p[0], p[1], p[2]);
  if (!plane) *error = "floor_points: the three points are on one line";
  return plane;
}
}  // namespace

ClusterSegmenter::ClusterSegmenter(const graph::Params& p) : ClusterSegmenter(Spec().From(p)) {}

ClusterSegmenter::ClusterSegmenter(const Options& o)
    : stride_(static_cast<int>(o.calibration_stride)),
      refine_every_(static_cast<int>(o.refine_every)),
      radius_(static_cast<float>(o.radius_m)),
      tolerance_(static_cast<float>(o.cluster_tolerance_m)),
      min_height_(static_cast<float>(o.min_height_m)),
      min_points_(static_cast<int>(o.min_cluster_points)),
      max_points_(static_cast<int>(o.max_cluster_points)),
      fallback_text_(o.floor_points) {
  objects_.radius_m = radius_;
  objects_.min_height_m = min_height_;
  objects_.tolerance_m = tolerance_;
  objects_.min_points = min_points_;
  objects_.max_points = max_points_;
  objects_.voxel_m = static_cast<float>(o.voxel_m);
  seg::ParseMethod(o.method, &objects_.method);  // one of the contract's choices
  objects_.organized.concave_deg = static_cast<float>(o.concave_deg);
  objects_.organized.noise_m = static_cast<float>(o.depth_noise_m);
  average_ = seg::DepthAverage(static_cast<int>(o.average_frames), objects_.organized.noise_m);
  ransac_.threshold_m = static_cast<float>(o.ransac_threshold_m);
  ransac_.max_tilt_deg = static_cast<float>(o.max_tilt_deg);
}

Status ClusterSegmenter::Open(graph::Context&) {
  std::string error;
  fallback_ = ParseThreePoints(fallback_text_, &error);
  if (!error.empty()) return InvalidArgument(error);
  return OkStatus();
}

void ClusterSegmenter::PublishFloor(graph::Context& ctx, msg::FloorSource source, int inliers,
                                    int64_t stamp) {
  auto& fbb = ctx.builder(kFloor);
  auto hdr = ctx.MakeHeader(kFloor, stamp);
  const Eigen::Vector3f p = -floor_->d * floor_->n;  // the floor point nearest the sensor
  const msg::Vec3 point(p.x(), p.y(), p.z());
  ctx.Emit(kFloor,
           msg::CreateFloorPlane(fbb, hdr, floor_->n.x(), floor_->n.y(), floor_->n.z(), floor_->d,
                                 source, static_cast<uint32_t>(inliers), &point));
}

Status ClusterSegmenter::Process(graph::Context& ctx) {
  if (const msg::DepthFrame* d = ctx.Get(kDepth)) {
    last_depth_ = ctx.input();
    return OnDepth(ctx, *d);
  }
  if (const msg::PointingTarget* t = ctx.Get(kTarget)) return OnTarget(ctx, *t);
  return OkStatus();
}

Status ClusterSegmenter::OnDepth(graph::Context& ctx, const msg::DepthFrame& f) {
  const int w = f.width(), h = f.height();
  if (f.depth_mm() == nullptr || static_cast<int64_t>(f.depth_mm()->size()) != int64_t{w} * h ||
      f.intrinsics() == nullptr || !(f.intrinsics()->fx() > 0) || !(f.intrinsics()->fy() > 0)) {
    last_depth_.reset();
    return InvalidArgument(fmt::format("depth frame {}: {}x{} with {} values", f.frame_index(), w,
                                       h, f.depth_mm() ? f.depth_mm()->size() : 0));
  }
  ++frames_;
  if (objects_.method == seg::Method::kOrganized) average_.Add(f.depth_mm()->data(), w, h);
  const bool calibrate = !floor_ || fallback_used_;
  const bool refine =
      floor_ && !fallback_used_ && refine_every_ > 0 && frames_ % refine_every_ == 0;
  if (!calibrate && !refine) return OkStatus();
  const auto* k = f.intrinsics();
  seg::DepthToPoints(f.depth_mm()->data(), w, h, {k->fx(), k->fy(), k->cx(), k->cy()}, stride_,
                     8000, &scratch_);
  seg::RansacOptions opt = ransac_;
  if (refine) {  // planes with a normal similar to the reference are floor
    opt.axis = floor_->n;
    opt.max_tilt_deg = std::min(opt.max_tilt_deg, 5.0f);
  }
  auto fit = seg::FitPlane(scratch_, opt, rng_);
  const bool plausible = fit && fit->inliers >= static_cast<int>(scratch_.size() / 10) &&
                         (!refine || std::fabs(fit->plane.d - floor_->d) < 0.05f);
  const int64_t stamp = f.header() ? f.header()->stamp_ns() : ctx.NowNs();
  if (plausible) {
    floor_ = fit->plane;
    fallback_used_ = false;
    PublishFloor(ctx, msg::FloorSource::Ransac, fit->inliers, stamp);
    return OkStatus();
  }
  if (refine) return OkStatus();  // keep the reference
  if (fallback_ && !fallback_used_) {
    floor_ = fallback_;
    fallback_used_ = true;
    ctx.Report(
        msg::Severity::Warning,
        fmt::format("floor calibration failed (no plane within {}° of the sensor's vertical axis "
                    "holding a tenth of the points): using the three floor points of the profile",
                    ransac_.max_tilt_deg));
    PublishFloor(ctx, msg::FloorSource::ThreePoints, 0, stamp);
  } else if (!fallback_) {
    ctx.Report(msg::Severity::Error,
               fmt::format("floor calibration failed on depth frame {} and the profile gives no "
                           "floor_points: no floor, so no pointed location",
                           f.frame_index()));
  }
  return OkStatus();
}

Status ClusterSegmenter::OnTarget(graph::Context& ctx, const msg::PointingTarget& t) {
  auto& fbb = ctx.builder(kObjects);
  const int64_t stamp = t.header() ? t.header()->stamp_ns() : ctx.NowNs();
  if (t.target() == nullptr) return InvalidArgument("pointing target without a location");
  const Eigen::Vector3f center(t.target()->x(), t.target()->y(), t.target()->z());
  if (!center.allFinite()) return InvalidArgument("pointing target with a non-finite location");
  std::vector<seg::ClusterStats> found;
  if (t.status() == msg::PointingStatus::Ok && floor_ && last_depth_ != nullptr) {
    const msg::DepthFrame* f = last_depth_->As<msg::DepthFrame>();
    const auto* k = f->intrinsics();
    const bool averaged = objects_.method == seg::Method::kOrganized &&
                          average_.width() == f->width() && average_.height() == f->height();
    seg::DetectObjects(averaged ? average_.depth().data() : f->depth_mm()->data(), f->width(),
                       f->height(), {k->fx(), k->fy(), k->cx(), k->cy()}, *floor_, center, objects_,
                       &scratch_, &crop_, &found, &organized_,
                       averaged ? average_.frames().data() : nullptr);
  }
  std::vector<flatbuffers::Offset<msg::ObjectCandidate>> cands;
  for (const auto& c : found) {
    std::vector<msg::Vec3> hull;
    for (const auto& p : c.hull) hull.emplace_back(p.x(), p.y(), p.z());
    const msg::Vec3 centroid(c.centroid.x(), c.centroid.y(), c.centroid.z());
    const msg::Vec3 lo(c.bbox_min.x(), c.bbox_min.y(), c.bbox_min.z()),
        hi(c.bbox_max.x(), c.bbox_max.y(), c.bbox_max.z());
    cands.push_back(msg::CreateObjectCandidate(fbb, &centroid, c.hull_area, &lo, &hi,
                                               static_cast<uint32_t>(c.points),
                                               fbb.CreateVectorOfStructs(hull), c.view_area));
  }
  auto vec = fbb.CreateVector(cands);
  auto hdr = ctx.MakeHeader(kObjects, stamp);
  const msg::Vec3 target(center.x(), center.y(), center.z());
  ctx.Emit(kObjects, msg::CreateObjectCandidates(fbb, hdr, &target, radius_, vec));
  return OkStatus();
}

DEIXIS_REGISTER_OPERATOR(ClusterSegmenter);

}  // namespace deixis::ops
