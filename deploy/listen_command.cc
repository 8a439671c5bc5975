// `deixis listen`.
#include "deploy/listen_command.h"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "deploy/cli_support.h"
#include "operators/speech/speech.h"

namespace deixis::cli {

using graph::Contract;
using graph::Registry;

// Yes/no answers from WAV files, with the recogniser the graph's speech_input uses.
int Listen(const std::vector<std::string>& wavs, const std::string& model,
           const std::string& json) {
  std::unique_ptr<speech::YesNoRecognizer> rec;
  if (auto st = speech::YesNoRecognizer::Create(model, &rec); !st.ok()) {
    std::fprintf(stderr, "deixis listen: %s\n", st.message().c_str());
    return 1;
  }
  nlohmann::json out = nlohmann::json::array();
  int bad = 0;
  for (const auto& path : wavs) {
    speech::Audio a;
    if (auto st = speech::ReadWav(path, &a); !st.ok()) {
      std::fprintf(stderr, "deixis listen: %s\n", st.message().c_str());
      ++bad;
      continue;
    }
    const auto r = rec->Recognize(speech::Resample(a.samples, a.rate, 16000));
    std::printf("%s: %s (confidence %.2f, heard \"%s\")\n", path.c_str(),
                speech::AnswerName(r.answer), r.confidence, r.hypothesis.c_str());
    out.push_back({{"file", path},
                   {"answer", speech::AnswerName(r.answer)},
                   {"confidence", r.confidence},
                   {"hypothesis", r.hypothesis}});
  }
  if (!json.empty() && !WriteJson(json, out)) return 1;
  return bad ? 1 : 0;
}

}  // namespace deixis::cli
