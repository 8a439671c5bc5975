// Utterances cut out of a microphone's stream: an energy detector over 20 ms frames with an
// adaptive noise floor, as the simple VADs of speech front ends are (e.g. the energy stage of
// WebRTC's and Sphinx's). A frame is voiced when its energy is `start_db` above the noise floor;
// `start_frames` voiced frames in a row start an utterance (with `preroll_ms` of what came before,
// so the first phoneme is not cut); it ends after `hangover_ms` without a voiced frame, or at
// `max_ms`. Shorter than `min_ms` of voice: a click, dropped. The floor follows the quietest frames
// (it falls at once, rises 0.5 dB a second), so a person in a noisy room is still heard.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace deixis::speech {

struct VadOptions {
  int rate = 16000;
  double start_db = 12;
  int start_frames = 3;
  double hangover_ms = 200;
  double preroll_ms = 200;
  double max_ms = 5000;
  double min_ms = 150;
  double floor_window_ms = 6000;  // longer than an utterance, so voice never becomes the floor
  double initial_floor_db = 35;
};

class VoiceActivity {
 public:
  explicit VoiceActivity(const VadOptions& o);
  struct Utterance {
    std::vector<int16_t> samples;
    int64_t first_sample = 0;  // index in the stream of its first sample
    int64_t voice_end = 0;     // index just after its last voiced sample
  };
  // Feeds samples; each utterance completed by them goes to `out`.
  void Feed(const int16_t* samples, size_t n, std::vector<Utterance>* out);
  bool in_utterance() const { return active_; }
  double noise_floor_db() const { return floor_db_; }

 private:
  void Frame(const int16_t* f, std::vector<Utterance>* out);
  VadOptions o_;
  int frame_ = 320;
  std::vector<int16_t> partial_;
  std::deque<int16_t> preroll_;
  size_t preroll_max_ = 0;
  int64_t position_ = 0;        // samples framed so far
  std::deque<double> history_;  // the last floor_window_ms of frame energies (dB)
  double floor_db_ = 0;
  int voiced_run_ = 0, silent_frames_ = 0;
  bool active_ = false;
  Utterance current_;
  int64_t voiced_samples_ = 0;
};

}  // namespace deixis::speech
