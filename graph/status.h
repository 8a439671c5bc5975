// Errors as values (MediaPipe/iceoryx style): the hot path returns Status, never throws.
#pragma once

#include <string>
#include <utility>

namespace deixis {

enum class StatusCode {
  kOk,
  kInvalidArgument,
  kNotFound,
  kDataLoss,
  kFailedPrecondition,
  kInternal,
  kEndOfStream
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  bool ok() const { return code_ == StatusCode::kOk; }
  // End of stream is its own status, not an error: a source that has played its recording.
  bool end_of_stream() const { return code_ == StatusCode::kEndOfStream; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status OkStatus() { return {}; }
inline Status InvalidArgument(std::string m) {
  return {StatusCode::kInvalidArgument, std::move(m)};
}
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status FailedPrecondition(std::string m) {
  return {StatusCode::kFailedPrecondition, std::move(m)};
}
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status EndOfStream() { return {StatusCode::kEndOfStream, "end of stream"}; }

#define DEIXIS_RETURN_IF_ERROR(expr) \
  do {                               \
    ::deixis::Status _st = (expr);   \
    if (!_st.ok()) return _st;       \
  } while (0)

}  // namespace deixis
