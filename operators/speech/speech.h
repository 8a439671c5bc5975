// Speech for the dialogue (paper 2.1.5: yes/no answers by voice): the robot's utterances with
// espeak-ng, and yes/no recognition with pocketsphinx (Debian's package and its US English model)
// restricted to a two-word grammar. Plain logic; the processes and the model are I/O done once
// or off the hot path.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "graph/status.h"

namespace deixis::speech {

struct Audio {
  int rate = 0;
  std::vector<int16_t> samples;  // mono
};

// Writes `text` spoken by espeak-ng (US English) to a WAV file.
Status SpeakToWav(const std::string& text, const std::string& wav_path, int words_per_minute = 150);

// Starts espeak-ng speaking `text` into `wav_path`, or to the audio device when `wav_path` is
// empty, without waiting for it: the process id is returned, for Finished() to collect.
Status StartSpeaking(const std::string& text, const std::string& wav_path, int words_per_minute,
                     int* pid);
// Whether a started espeak-ng has ended (without blocking unless `wait`); a failure is an error.
bool Finished(int pid, bool wait, Status* result);
// Whether this machine has a sound card to play on (an ALSA playback device or a PulseAudio /
// PipeWire server of the user).
bool AudioDevicePresent();

// `text` spoken by espeak-ng (US English) at `words_per_minute` and `pitch` (0-99), in memory.
Status Synthesize(const std::string& text, int words_per_minute, int pitch, Audio* out);
// A PCM WAV file, 16-bit, mono or the first channel of several.
Status ReadWav(const std::string& path, Audio* out);
// Linear-interpolation resampling (enough for speech recognition at 16 kHz).
std::vector<int16_t> Resample(const std::vector<int16_t>& in, int from_rate, int to_rate);

enum class Answer { kYes, kNo, kUnknown };
const char* AnswerName(Answer a);

struct Recognition {
  Answer answer = Answer::kUnknown;
  std::string hypothesis;
  double confidence = 0;  // pocketsphinx's posterior probability of the hypothesis, 0..1
};

class YesNoRecognizer {
 public:
  // Loads the acoustic model and dictionary from `model_dir` (default: Debian's
  // pocketsphinx-en-us).
  static Status Create(const std::string& model_dir, std::unique_ptr<YesNoRecognizer>* out);
  ~YesNoRecognizer();
  // One utterance of 16 kHz mono audio.
  Recognition Recognize(const std::vector<int16_t>& pcm16k);

 private:
  YesNoRecognizer() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

inline constexpr const char* kDefaultModelDir = "/usr/share/pocketsphinx/model/en-us";

}  // namespace deixis::speech
