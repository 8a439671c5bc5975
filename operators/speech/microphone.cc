#include "operators/speech/microphone.h"

#include <fmt/format.h>
#include <pulse/pulseaudio.h>

#include <cstring>

namespace deixis::speech {
namespace {

// PulseAudio's asynchronous API on a mainloop of our own that is only ever iterated here,
// without blocking once open: no thread of its own, nothing happens between two Reads.
class PulseMicrophone final : public Microphone {
 public:
  ~PulseMicrophone() override {
    if (stream_ != nullptr) {
      pa_stream_disconnect(stream_);
      pa_stream_unref(stream_);
    }
    if (context_ != nullptr) {
      pa_context_disconnect(context_);
      pa_context_unref(context_);
    }
    if (loop_ != nullptr) pa_mainloop_free(loop_);
  }

  Status Open(const std::string& device, int rate) {
    loop_ = pa_mainloop_new();
    context_ = pa_context_new(pa_mainloop_get_api(loop_), "deixis");
    if (loop_ == nullptr || context_ == nullptr) return Internal("microphone: out of memory");
    if (pa_context_connect(context_, nullptr, PA_CONTEXT_NOAUTOSPAWN, nullptr) < 0)
      return FailedPrecondition(
          fmt::format("microphone: no sound server: {}", pa_strerror(pa_context_errno(context_))));
    for (;;) {  // the connection either comes up or fails, promptly
      const pa_context_state_t s = pa_context_get_state(context_);
      if (s == PA_CONTEXT_READY) break;
      if (!PA_CONTEXT_IS_GOOD(s))
        return FailedPrecondition(fmt::format("microphone: no sound server: {}",
                                              pa_strerror(pa_context_errno(context_))));
      if (pa_mainloop_iterate(loop_, 1, nullptr) < 0)
        return FailedPrecondition("microphone: mainloop");
    }
    const pa_sample_spec spec{PA_SAMPLE_S16LE, static_cast<uint32_t>(rate), 1};
    stream_ = pa_stream_new(context_, "deixis microphone", &spec, nullptr);
    if (stream_ == nullptr) return Internal("microphone: cannot make a record stream");
    pa_buffer_attr attr;
    std::memset(&attr, 0xff, sizeof attr);                 // the server's defaults ...
    attr.fragsize = static_cast<uint32_t>(rate / 50 * 2);  // ... but 20 ms fragments
    const char* dev = device.empty() ? nullptr : device.c_str();
    if (pa_stream_connect_record(stream_, dev, &attr, PA_STREAM_ADJUST_LATENCY) < 0)
      return NotFound(fmt::format("microphone '{}': {}", device.empty() ? "default" : device,
                                  pa_strerror(pa_context_errno(context_))));
    for (;;) {
      const pa_stream_state_t s = pa_stream_get_state(stream_);
      if (s == PA_STREAM_READY) break;
      if (!PA_STREAM_IS_GOOD(s))
        return NotFound(fmt::format("microphone '{}': {}", device.empty() ? "default" : device,
                                    pa_strerror(pa_context_errno(context_))));
      if (pa_mainloop_iterate(loop_, 1, nullptr) < 0)
        return FailedPrecondition("microphone: mainloop");
    }
    return OkStatus();
  }

  Status Read(std::vector<int16_t>* out) override {
    for (int i = 0; i < 256 && pa_mainloop_iterate(loop_, 0, nullptr) > 0; ++i) {
    }
    if (pa_context_get_state(context_) != PA_CONTEXT_READY ||
        pa_stream_get_state(stream_) != PA_STREAM_READY)
      return FailedPrecondition(fmt::format("microphone: the device went away ({})",
                                            pa_strerror(pa_context_errno(context_))));
    while (pa_stream_readable_size(stream_) > 0) {
      const void* data = nullptr;
      size_t n = 0;
      if (pa_stream_peek(stream_, &data, &n) < 0) break;
      if (n == 0) break;
      if (data != nullptr) {  // NULL with a size: a hole, skipped
        const auto* s = static_cast<const int16_t*>(data);
        out->insert(out->end(), s, s + n / 2);
      }
      pa_stream_drop(stream_);
    }
    return OkStatus();
  }

 private:
  pa_mainloop* loop_ = nullptr;
  pa_context* context_ = nullptr;
  pa_stream* stream_ = nullptr;
};

}  // namespace

Status OpenMicrophone(const std::string& device, int rate, std::unique_ptr<Microphone>* out) {
  auto m = std::make_unique<PulseMicrophone>();
  DEIXIS_RETURN_IF_ERROR(m->Open(device, rate));
  *out = std::move(m);
  return OkStatus();
}

}  // namespace deixis::speech
