// Seeds for the message, envelope, invocation-log and capture fuzzers from a real capture: every
// message as [type byte][its bytes] (the type byte as fuzz_message reads it) and as a DDS sample
// (fuzz_envelope, in the fixed and the variable-size envelope), every invocation-log batch as
// [input count][batch], and the capture itself whole and cut at a few places.
// Usage: fuzz_corpus CAPTURE OUT_DIR  (writes OUT_DIR/{message,envelope,invocations,mcap}/)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "graph/invocation_log.h"
#include "graph/mcap.h"
#include "messages/messages.h"

namespace {

void Write(const std::filesystem::path& p, uint8_t prefix, const uint8_t* data, size_t size) {
  std::ofstream f(p, std::ios::binary);
  f.put(static_cast<char>(prefix));
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_corpus CAPTURE OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[2];
  for (const char* d : {"message", "envelope", "invocations", "mcap"})
    std::filesystem::create_directories(out / d);
  std::unique_ptr<deixis::mcap::Reader> r;
  if (auto st = deixis::mcap::Reader::Open(argv[1], &r); !st.ok()) {
    std::fprintf(stderr, "fuzz_corpus: %s\n", st.message().c_str());
    return 1;
  }
  size_t count = 0;
  const deixis::msg::MessageTypeInfo* types = deixis::msg::AllMessageTypes(&count);
  std::map<uint16_t, const deixis::mcap::Channel*> channel;
  for (const auto& c : r->channels()) channel[c.id] = &c;
  std::map<std::string, int> per_type;
  size_t messages = 0, logs = 0;
  for (const auto& m : r->messages()) {
    const deixis::mcap::Channel* c = channel[m.channel_id];
    if (c->message_encoding == deixis::graph::kInvocationEncoding) {
      const auto it = c->metadata.find("inputs");
      const int ports = it == c->metadata.end() ? 0 : std::stoi(it->second);
      Write(out / "invocations" / ("log" + std::to_string(logs++)), static_cast<uint8_t>(ports),
            m.data.data(), m.data.size());
      continue;
    }
    const auto t = c->metadata.find("type");
    if (t == c->metadata.end()) continue;
    // A few of each type (the features topic alone has hundreds).
    if (per_type[t->second]++ >= 8) continue;
    for (size_t i = 0; i < count; ++i) {
      if (types[i].name != t->second) continue;
      const std::string name = t->second + std::to_string(per_type[t->second]);
      Write(out / "message" / name, static_cast<uint8_t>(i), m.data.data(), m.data.size());
      // As a DDS sample: CDR little-endian encapsulation, then the envelope {offset 0, size, data}.
      std::vector<uint8_t> sample{0, 1, 0, 0};
      const uint32_t offset = 0, n = static_cast<uint32_t>(m.data.size());
      sample.insert(sample.end(), reinterpret_cast<const uint8_t*>(&offset),
                    reinterpret_cast<const uint8_t*>(&offset) + 4);
      sample.insert(sample.end(), reinterpret_cast<const uint8_t*>(&n),
                    reinterpret_cast<const uint8_t*>(&n) + 4);
      sample.insert(sample.end(), m.data.begin(), m.data.end());
      sample.resize(sample.size() + 64, 0);  // the envelope's unused tail
      Write(out / "envelope" / name, static_cast<uint8_t>(i), sample.data(), sample.size());
      // And as the variable-size envelope of topics between hosts: {length, bytes}.
      std::vector<uint8_t> var{0, 1, 0, 0};
      var.insert(var.end(), reinterpret_cast<const uint8_t*>(&n),
                 reinterpret_cast<const uint8_t*>(&n) + 4);
      var.insert(var.end(), m.data.begin(), m.data.end());
      Write(out / "envelope" / (name + "_var"), static_cast<uint8_t>(0x80 | i), var.data(),
            var.size());
    }
    ++messages;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut : {bytes.size(), bytes.size() / 2, size_t{70000}, size_t{4096}}) {
    if (cut > bytes.size()) continue;
    std::ofstream(out / "mcap" / ("cut" + std::to_string(cut)), std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(cut));
  }
  std::printf("fuzz_corpus: %zu messages, %zu invocation-log batches, 4 captures from %s\n",
              messages, logs, argv[1]);
  return 0;
}
