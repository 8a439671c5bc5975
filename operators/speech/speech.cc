#include "operators/speech/speech.h"

#include <fmt/format.h>
#include <fsg_model.h>
#include <jsgf.h>
#include <pocketsphinx.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>

extern char** environ;

namespace deixis::speech {

const char* AnswerName(Answer a) {
  switch (a) {
    case Answer::kYes:
      return "yes";
    case Answer::kNo:
      return "no";
    case Answer::kUnknown:
      return "unknown";
  }
  return "?";
}

Status StartSpeaking(const std::string& text, const std::string& wav_path, int wpm, int* pid_out) {
  const std::string speed = std::to_string(wpm);
  std::vector<std::string> args = {"espeak-ng", "-v", "en-us", "-s", speed};
  if (!wav_path.empty()) args.insert(args.end(), {"-w", wav_path});
  args.insert(args.end(), {"--", text});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, "espeak-ng", nullptr, nullptr, argv.data(), environ) != 0)
    return NotFound("espeak-ng is not installed (apt-get install espeak-ng)");
  *pid_out = pid;
  return OkStatus();
}

bool Finished(int pid, bool wait, Status* result) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, wait ? 0 : WNOHANG);
  if (r == 0) return false;
  if (r < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    *result = Internal(fmt::format("espeak-ng (pid {}) failed: {}", pid,
                                   r < 0               ? "lost"
                                   : WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status))
                                                       : "killed"));
  else
    *result = OkStatus();
  return true;
}

bool AudioDevicePresent() {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/snd", ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("pcmC", 0) == 0 && n.back() == 'p') return true;  // an ALSA playback device
  }
  const char* xdg = std::getenv("XDG_RUNTIME_DIR");
  if (std::getenv("PULSE_SERVER") != nullptr) return true;
  return xdg != nullptr && (std::filesystem::exists(std::string(xdg) + "/pulse/native", ec) ||
                            std::filesystem::exists(std::string(xdg) + "/pipewire-0", ec));
}

Status SpeakToWav(const std::string& text, const std::string& wav_path, int wpm) {
  int pid = 0;
  DEIXIS_RETURN_IF_ERROR(StartSpeaking(text, wav_path, wpm, &pid));
  Status done;
  Finished(pid, true, &done);
  return done.ok()
             ? OkStatus()
             : Internal(fmt::format("espeak-ng failed to write {}: {}", wav_path, done.message()));
}

namespace {
Status ParseWav(const std::vector<char>& data, const std::string& what, Audio* out) {
  auto u16 = [&](size_t o) {
    uint16_t v;
    std::memcpy(&v, data.data() + o, 2);
    return v;
  };
  auto u32 = [&](size_t o) {
    uint32_t v;
    std::memcpy(&v, data.data() + o, 4);
    return v;
  };
  if (data.size() < 12 || std::memcmp(data.data(), "RIFF", 4) != 0 ||
      std::memcmp(data.data() + 8, "WAVE", 4) != 0)
    return DataLoss(fmt::format("{}: not a RIFF/WAVE file", what));
  int channels = 0, bits = 0;
  *out = Audio{};
  for (size_t o = 12; o + 8 <= data.size();) {
    const uint32_t size = u32(o + 4);
    const size_t body = o + 8;
    if (std::memcmp(data.data() + o, "fmt ", 4) == 0 && size >= 16 && body + 16 <= data.size()) {
      if (u16(body) != 1) return DataLoss(fmt::format("{}: not PCM", what));
      channels = u16(body + 2);
      out->rate = static_cast<int>(u32(body + 4));
      bits = u16(body + 14);
    } else if (std::memcmp(data.data() + o, "data", 4) == 0) {
      if (bits != 16 || channels < 1)
        return DataLoss(
            fmt::format("{}: {} bits, {} channels; 16-bit PCM needed", what, bits, channels));
      // A rate no microphone has (0, negative as a signed int, or absurd) is no sound to resample.
      if (out->rate < 1000 || out->rate > 384000)
        return DataLoss(fmt::format("{}: a sample rate of {} Hz (1 to 384 kHz expected)", what,
                                    static_cast<uint32_t>(out->rate)));
      // espeak-ng writes a data size of 0x7fffffff when streaming: use what is there.
      const size_t n =
          std::min<size_t>(size, data.size() - body) / (2 * static_cast<size_t>(channels));
      out->samples.resize(n);
      for (size_t i = 0; i < n; ++i)
        std::memcpy(&out->samples[i], data.data() + body + i * 2 * channels, 2);
      return OkStatus();
    }
    o = body + size + (size & 1);
  }
  return DataLoss(fmt::format("{}: no data chunk", what));
}
}  // namespace

Status ReadWav(const std::string& path, Audio* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return NotFound(fmt::format("{}: cannot open", path));
  std::vector<char> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return ParseWav(data, path, out);
}

Status Synthesize(const std::string& text, int wpm, int pitch, Audio* out) {
  int fd[2];
  if (pipe(fd) != 0) return Internal("cannot make a pipe for espeak-ng");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  const std::string speed = std::to_string(wpm), p = std::to_string(pitch);
  std::vector<std::string> args = {"espeak-ng", "-v", "en-us",    "-s", speed,
                                   "-p",        p,    "--stdout", "--", text};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  const int spawned = posix_spawnp(&pid, "espeak-ng", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd[1]);
  if (spawned != 0) {
    close(fd[0]);
    return NotFound("espeak-ng is not installed (apt-get install espeak-ng)");
  }
  std::vector<char> data;
  char buf[65536];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    data.insert(data.end(), buf, buf + n);
  }
  close(fd[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return Internal(fmt::format("espeak-ng failed to speak \"{}\"", text));
  return ParseWav(data, "espeak-ng's output", out);
}

std::vector<int16_t> Resample(const std::vector<int16_t>& in, int from, int to) {
  if (from == to || in.empty()) return in;
  if (from <= 0 || to <= 0) return {};  // no rate: no samples (ReadWav refuses such files)
  const size_t n = static_cast<size_t>(static_cast<double>(in.size()) * to / from);
  std::vector<int16_t> out(n);
  for (size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * from / to;
    const size_t k = static_cast<size_t>(x);
    const double t = x - static_cast<double>(k);
    const double a = in[std::min(k, in.size() - 1)], b = in[std::min(k + 1, in.size() - 1)];
    out[i] = static_cast<int16_t>(std::lround(a + t * (b - a)));
  }
  return out;
}

// pocketsphinx (with sphinxbase) logs through one process-wide FILE: a decoder made with
// `-logfn` opens that file and closes the one before, so two recognizers made at once on two
// threads (`deixis simulate` runs episodes in parallel) can close the same FILE twice and corrupt
// the heap (seen once: simulate aborting with "unaligned tcache chunk detected"). So decoders are
// made and freed one at a time, and the log goes to /dev/null once, set by the first; the decoders
// themselves are independent.
namespace {
std::mutex g_pocketsphinx_mu;
bool g_pocketsphinx_log_set = false;
}  // namespace

struct YesNoRecognizer::Impl {
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  ~Impl() {
    std::lock_guard<std::mutex> lk(g_pocketsphinx_mu);
    if (ps) ps_free(ps);
    if (config) cmd_ln_free_r(config);
  }
};

YesNoRecognizer::~YesNoRecognizer() = default;

Status YesNoRecognizer::Create(const std::string& dir, std::unique_ptr<YesNoRecognizer>* out) {
  auto r = std::unique_ptr<YesNoRecognizer>(new YesNoRecognizer());
  r->impl_ = std::make_unique<Impl>();
  const std::string hmm = dir + "/en-us", dict = dir + "/cmudict-en-us.dict";
  std::lock_guard<std::mutex> lk(g_pocketsphinx_mu);
  r->impl_->config = g_pocketsphinx_log_set
                         ? cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict",
                                       dict.c_str(), nullptr)
                         : cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict",
                                       dict.c_str(), "-logfn", "/dev/null", nullptr);
  if (r->impl_->config == nullptr)
    return NotFound(
        fmt::format("pocketsphinx: no model in {} (apt-get install pocketsphinx-en-us)", dir));
  r->impl_->ps = ps_init(r->impl_->config);
  if (r->impl_->ps == nullptr)
    return Internal(fmt::format("pocketsphinx: cannot load the model in {}", dir));
  g_pocketsphinx_log_set = true;
  // Only the two answers, each optionally repeated, and silence. Built here rather than by
  // ps_set_jsgf_string, which in Debian's pocketsphinx (0.8+5prealpha) never frees the grammar it
  // parses: 7.4 KB lost per recognizer (LeakSanitizer, and +12.9 MB over bench/soak.sh's 1,800
  // graphs). The search keeps its own reference to the FSG (as ps_set_jsgf_string's own
  // fsg_model_free after ps_set_fsg assumes).
  jsgf_t* grammar =
      jsgf_parse_string("#JSGF V1.0; grammar yesno; public <answer> = (yes | no)+;", nullptr);
  jsgf_rule_t* rule = grammar != nullptr ? jsgf_get_public_rule(grammar) : nullptr;
  fsg_model_t* fsg = rule != nullptr ? jsgf_build_fsg(grammar, rule, ps_get_logmath(r->impl_->ps),
                                                      cmd_ln_float32_r(r->impl_->config, "-lw"))
                                     : nullptr;
  const int set = fsg != nullptr ? ps_set_fsg(r->impl_->ps, "yesno", fsg) : -1;
  if (fsg != nullptr) fsg_model_free(fsg);
  if (grammar != nullptr) jsgf_grammar_free(grammar);
  if (set != 0 || ps_set_search(r->impl_->ps, "yesno") != 0)
    return Internal("pocketsphinx: cannot set the yes/no grammar");
  *out = std::move(r);
  return OkStatus();
}

Recognition YesNoRecognizer::Recognize(const std::vector<int16_t>& pcm) {
  Recognition r;
  ps_decoder_t* ps = impl_->ps;
  if (ps_start_utt(ps) < 0) return r;
  ps_process_raw(ps, pcm.data(), pcm.size(), FALSE, TRUE);
  ps_end_utt(ps);
  int32 score = 0;
  const char* hyp = ps_get_hyp(ps, &score);
  if (hyp == nullptr) return r;
  r.hypothesis = hyp;
  r.confidence =
      std::exp(static_cast<double>(ps_get_prob(ps)) * std::log(1.0001));  // logmath base 1.0001
  const bool yes = r.hypothesis.find("yes") != std::string::npos,
             no = r.hypothesis.find("no") != std::string::npos;
  r.answer = yes == no ? Answer::kUnknown : yes ? Answer::kYes : Answer::kNo;
  return r;
}

}  // namespace deixis::speech
