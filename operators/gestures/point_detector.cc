#include "operators/gestures/point_detector.h"

#include <cmath>
#include <utility>

namespace deixis::gestures {

void PointDetector::Step(Hold& h, Side side, const ArmInput& a, int64_t index,
                         std::vector<Event>* out) {
  constexpr int64_t kMaxLostFrames = 2;
  auto end_hold = [&] {
    if (h.recognized) out->push_back({Event::Type::kEnded, side, h.begin, h.last});
    h = Hold{};
  };
  if (!a.valid) {
    if (h.count > 0 && index - h.last > kMaxLostFrames) end_hold();
    return;
  }
  const Eigen::Vector3f forearm = a.hand - a.elbow;
  const float n = forearm.norm();
  const bool aims_down =
      n > 1e-3f && forearm.y() / n <= std::sin(p_.max_rise_deg * static_cast<float>(M_PI) / 180.0f);
  const bool pose = a.hip_hand > p_.min_hand_hip_m && a.elbow_angle > p_.min_elbow_rad && aims_down;
  const bool still = h.count == 0 || (a.hand - h.hand).norm() <= p_.max_hand_step_m;
  if (!pose || !still || (h.count > 0 && index - h.last > kMaxLostFrames + 1)) {
    end_hold();
    if (!pose) return;
  }
  if (h.count == 0) h.begin = index;
  ++h.count;
  h.last = index;
  h.hand = a.hand;
  if (!h.recognized && h.count >= p_.frames) {
    h.recognized = true;
    out->push_back({Event::Type::kRecognized, side, h.begin, index});
  }
}

void PointDetector::Push(const FrameInput& f, std::vector<Event>* out) {
  Step(left_, Side::kLeft, f.left, f.index, out);
  Step(right_, Side::kRight, f.right, f.index, out);
}

void PointDetector::Flush(int64_t, std::vector<Event>* out) {
  for (auto [h, side] : {std::pair{&left_, Side::kLeft}, std::pair{&right_, Side::kRight}}) {
    if (h->recognized) out->push_back({Event::Type::kEnded, side, h->begin, h->last});
    *h = Hold{};
  }
}

}  // namespace deixis::gestures
