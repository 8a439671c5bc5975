// All deixis message types, and what the runtime needs to know about each of them generically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "messages/audio_generated.h"
#include "messages/body_generated.h"
#include "messages/depth_generated.h"
#include "messages/dialogue_generated.h"
#include "messages/features_generated.h"
#include "messages/floor_generated.h"
#include "messages/gesture_generated.h"
#include "messages/header_generated.h"
#include "messages/health_generated.h"
#include "messages/objects_generated.h"
#include "messages/pointing_generated.h"
#include "messages/robot_generated.h"
#include "messages/truth_generated.h"

namespace deixis::msg {

// X-macro over every top-level message table. Each has `header` as its first field.
#define DEIXIS_MESSAGE_TYPES(X) \
  X(BodyFrame)                  \
  X(DepthFrame)                 \
  X(FeatureFrame)               \
  X(GestureEvent)               \
  X(PointingTarget)             \
  X(FloorPlane)                 \
  X(ObjectCandidates)           \
  X(Question)                   \
  X(Answer)                     \
  X(Decision)                   \
  X(RobotCommand)               \
  X(RobotStatus)                \
  X(DeadlineMiss)               \
  X(HealthEvent)                \
  X(AudioFrame)                 \
  X(TruthEvent)

// The runtime reads the header of any message without knowing its type, so `header` must be field 0
// (vtable offset 4) of every message table: checked at compile time here.
#define DEIXIS_CHECK_HEADER_FIRST(T) \
  static_assert(T::VT_HEADER == 4, #T ": `header` must be the first field of a message table");
DEIXIS_MESSAGE_TYPES(DEIXIS_CHECK_HEADER_FIRST)
#undef DEIXIS_CHECK_HEADER_FIRST

// Short, stable name of a message type ("BodyFrame"): what profiles, contracts and captures use.
template <typename T>
constexpr std::string_view TypeName();
#define DEIXIS_TYPE_NAME(T)                  \
  template <>                                \
  constexpr std::string_view TypeName<T>() { \
    return #T;                               \
  }
DEIXIS_MESSAGE_TYPES(DEIXIS_TYPE_NAME)
#undef DEIXIS_TYPE_NAME

template <typename T>
concept MessageType = requires {
  TypeName<T>();
}
&&std::is_base_of_v<flatbuffers::Table, T>;

struct MessageTypeInfo {
  std::string_view name;
  // Runs the flatbuffers Verifier over a whole buffer of this type.
  bool (*verify)(const uint8_t* data, size_t size);
};

// nullptr when `name` is no message type.
const MessageTypeInfo* FindMessageType(std::string_view name);
// Every message type, in declaration order.
const MessageTypeInfo* AllMessageTypes(size_t* count);

// The header of any message buffer. The buffer must have been verified (or built in-process).
inline const Header* HeaderOf(const uint8_t* data) {
  auto* table = flatbuffers::GetRoot<flatbuffers::Table>(data);
  return table->GetPointer<const Header*>(4);
}

}  // namespace deixis::msg
