// FeatureFrame message -> the recognisers' plain inputs (the only place the two meet).
#pragma once

#include "messages/messages.h"
#include "operators/gestures/frame_input.h"

namespace deixis::gestures {

inline ArmInput ArmFromMessage(const msg::ArmFeatures* a) {
  ArmInput in;
  if (a == nullptr || !a->valid()) return in;
  in.valid = true;
  in.neck_hand = a->neck_hand();
  in.elbow_angle = a->elbow_angle();
  in.hip_hand = a->hip_hand();
  in.hand = {a->hand().x(), a->hand().y(), a->hand().z()};
  in.elbow = {a->elbow().x(), a->elbow().y(), a->elbow().z()};
  in.shoulder = {a->shoulder().x(), a->shoulder().y(), a->shoulder().z()};
  return in;
}

}  // namespace deixis::gestures
