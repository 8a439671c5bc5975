// A microphone through the sound server (PulseAudio, or PipeWire's PulseAudio service), 16 kHz
// mono 16-bit, read without blocking: what the sensor side (depth_ingest) polls every 20 ms.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "graph/status.h"

namespace deixis::speech {

class Microphone {
 public:
  virtual ~Microphone() = default;
  // Appends what was recorded since the last call (nothing when nothing came). An error: the
  // device went away (the stream failed); the caller may Open again.
  virtual Status Read(std::vector<int16_t>* out) = 0;
};

// `device`: the sound server's source name (`pactl list short sources`), empty for its default.
// A missing server or device, or one that cannot be opened, is an error naming it.
Status OpenMicrophone(const std::string& device, int rate, std::unique_ptr<Microphone>* out);

}  // namespace deixis::speech
