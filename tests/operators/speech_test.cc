// A real round trip: espeak-ng says "yes" and "no" into WAV files, pocketsphinx hears them.
#include "operators/speech/speech.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace deixis::speech {
namespace {

Recognition SayAndHear(YesNoRecognizer& r, const std::string& text) {
  const std::string wav = (std::filesystem::temp_directory_path() / ("deixis-speech-" + text + ".wav")).string();
  Status st = SpeakToWav(text, wav);
  EXPECT_TRUE(st.ok()) << st.message();
  Audio a;
  st = ReadWav(wav, &a);
  EXPECT_TRUE(st.ok()) << st.message();
  EXPECT_GT(a.samples.size(), 1000u);
  return r.Recognize(Resample(a.samples, a.rate, 16000));
}

TEST(Speech, EspeakYesAndNoAreRecognisedByPocketsphinx) {
  std::unique_ptr<YesNoRecognizer> r;
  Status st = YesNoRecognizer::Create(kDefaultModelDir, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  Recognition yes = SayAndHear(*r, "yes");
  EXPECT_EQ(yes.answer, Answer::kYes) << yes.hypothesis;
  Recognition no = SayAndHear(*r, "no");
  EXPECT_EQ(no.answer, Answer::kNo) << no.hypothesis;
  // Silence is no answer.
  Recognition silence = r->Recognize(std::vector<int16_t>(16000, 0));
  EXPECT_EQ(silence.answer, Answer::kUnknown) << silence.hypothesis;
}

TEST(Speech, AFileThatIsNotAWavIsAClearError) {
  const auto p = std::filesystem::temp_directory_path() / "not-a.wav";
  { std::ofstream(p) << "hello"; }
  Audio a;
  Status st = ReadWav(p.string(), &a);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("not a RIFF/WAVE file"), std::string::npos);
}

TEST(Speech, ResamplingKeepsTheDuration) {
  std::vector<int16_t> in(22050, 100);
  EXPECT_EQ(Resample(in, 22050, 16000).size(), 16000u);
}

}  // namespace
}  // namespace deixis::speech
