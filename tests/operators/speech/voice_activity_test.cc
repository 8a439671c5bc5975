// Utterances cut from a stream: onset with its pre-roll, hang-over, clicks, the longest cut, and a
// noisy room.
#include "operators/speech/voice_activity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace deixis::speech {
namespace {

constexpr int kRate = 16000;

// `seconds` of noise at `noise` RMS, with a 300 Hz tone of `tone` amplitude from `on` to `off`.
std::vector<int16_t> Stream(double seconds, double noise, double tone, double on, double off) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, noise);
  std::vector<int16_t> s(static_cast<size_t>(seconds * kRate));
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = double(i) / kRate;
    double v = noise > 0 ? n(rng) : 0;
    if (t >= on && t < off) v += tone * std::sin(2 * M_PI * 300 * t);
    s[i] = static_cast<int16_t>(std::clamp(v, -32768.0, 32767.0));
  }
  return s;
}

std::vector<VoiceActivity::Utterance> Cut(const std::vector<int16_t>& s, VadOptions o = {}) {
  VoiceActivity vad(o);
  std::vector<VoiceActivity::Utterance> out;
  for (size_t i = 0; i < s.size(); i += 333)  // as a microphone delivers: any chunk size
    vad.Feed(s.data() + i, std::min<size_t>(333, s.size() - i), &out);
  return out;
}

TEST(VoiceActivity, AWordIsCutWithItsPrerollAndEndsAfterTheHangover) {
  const auto u = Cut(Stream(3.0, 3, 8000, 1.0, 1.4));
  ASSERT_EQ(u.size(), 1u);
  // Three voiced frames start it (the onset + 40 ms); it keeps the 200 ms before that.
  EXPECT_NEAR(u[0].first_sample / double(kRate), 1.0 + 0.04 - 0.2, 0.021);
  EXPECT_NEAR(u[0].voice_end / double(kRate), 1.4, 0.025);
  // From the pre-roll to the end of the hang-over.
  EXPECT_NEAR(u[0].samples.size() / double(kRate), (1.4 + 0.2) - 0.84, 0.03);
}

TEST(VoiceActivity, AWordSaidAtOnceIsHeardBeforeTheRoomIs) {
  const auto u = Cut(Stream(2.0, 3, 8000, 0.0, 0.4));
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NEAR(u[0].voice_end / double(kRate), 0.4, 0.025);
}

TEST(VoiceActivity, AClickIsNoUtteranceAndTheLongestIsCut) {
  EXPECT_TRUE(Cut(Stream(2.0, 3, 8000, 1.0, 1.08)).empty());  // 80 ms of sound
  const auto u = Cut(Stream(9.0, 3, 8000, 1.0, 8.0));         // 7 s without a pause
  ASSERT_GE(u.size(), 1u);
  EXPECT_NEAR(u[0].samples.size() / double(kRate), 5.0, 0.03);
}

TEST(VoiceActivity, InANoisyRoomOnlyWhatStandsOutOfTheNoiseIsVoice) {
  // 45 dB of noise (RMS 180): after the window the floor is the room's; a tone 20 dB over it is
  // voice, the noise alone never is.
  auto s = Stream(14.0, 180, 1800, 10.0, 10.5);
  const auto u = Cut(s);
  ASSERT_EQ(u.size(), 1u) << "the noise itself was cut as utterances";
  EXPECT_NEAR(u[0].voice_end / double(kRate), 10.5, 0.05);
  EXPECT_TRUE(Cut(Stream(14.0, 180, 0, 0, 0)).size() <=
              1u);  // at most the start, before the room is known
}

}  // namespace
}  // namespace deixis::speech
