// A capture file: read whole (summary, chunks, CRCs, indexes) and, when it reads, by time range
// through the chunk indexes; every message then verified against its channel's stored schema, as
// `deixis inspect` does.
#include <flatbuffers/reflection.h>

#include "graph/mcap.h"
#include "graph/message_text.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = deixis::fuzz::WriteInput("in.mcap", data, size);
  std::unique_ptr<deixis::mcap::Reader> r;
  if (!deixis::mcap::Reader::Open(path, &r).ok()) return 0;
  for (const auto& m : r->messages()) {
    const deixis::mcap::Channel* c = nullptr;
    for (const auto& ch : r->channels())
      if (ch.id == m.channel_id) c = &ch;
    const deixis::mcap::Schema* s = c ? r->FindSchema(c->schema_id) : nullptr;
    if (s == nullptr || s->encoding != "flatbuffer" || s->data.empty()) continue;
    std::string why;
    if (!deixis::graph::SchemaIsSound(s->data.data(), s->data.size(), &why)) continue;
    const reflection::Schema* schema = reflection::GetSchema(s->data.data());
    (void)flatbuffers::Verify(*schema, *schema->root_table(), m.data.data(), m.data.size());
  }
  if (!r->messages().empty()) {
    std::vector<deixis::mcap::Message> part;
    const uint64_t a = r->messages().front().log_time, b = r->messages().back().log_time;
    (void)r->ReadRange(a + (b - a) / 2, b + 1, &part);
  }
  return 0;
}
