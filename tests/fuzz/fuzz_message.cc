// Any flatbuffers message as received from another process or a capture: the first byte picks
// the type, the rest is the buffer. Verified, then (when it verifies) read all the way: as JSON
// (every field), its header, and compared field by field with itself.
#include <cstdint>
#include <string>

#include "graph/compare.h"
#include "graph/message.h"
#include "graph/message_text.h"
#include "messages/messages.h"
#include "messages/schemas.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  size_t count = 0;
  const deixis::msg::MessageTypeInfo* types = deixis::msg::AllMessageTypes(&count);
  const deixis::msg::MessageTypeInfo& t = types[data[0] % count];
  deixis::graph::MessagePtr m;
  // A copy, aligned as a received buffer is (the DDS envelope's data is 8-aligned).
  std::vector<uint8_t> bytes(data + 1, data + size);
  if (!deixis::graph::MessageFromBytes(t.name, std::move(bytes), &m).ok()) return 0;
  std::string json;
  (void)deixis::graph::MessageToJson(t.name, m->data(), &json);
  if (const deixis::msg::Header* h = deixis::msg::HeaderOf(m->data())) (void)h->seq();
  const uint8_t* bfbs = nullptr;
  size_t n = 0;
  if (deixis::msg::BinarySchema(std::string(t.name), &bfbs, &n)) {
    if (deixis::graph::CompareMessages(bfbs, m->data(), m->data(), {}))
      std::abort();  // a message equals itself
  }
  return 0;
}
