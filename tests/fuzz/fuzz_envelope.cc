// The DDS receive path, from the bytes a sample arrives as: the first byte picks the topic's
// message type, the rest is the serialized sample (the 4-byte CDR encapsulation header, then the
// envelope {offset, size, data}; with the first byte's top bit, the variable-size envelope
// {length, bytes} of topics between hosts). As the reader does: a big-endian or malformed envelope
// is dropped; the message in it is verified in place, then read all the way (as JSON).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "graph/dds_transport.h"
#include "graph/message.h"
#include "graph/message_text.h"
#include "messages/messages.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 + 4) return 0;
  size_t count = 0;
  const deixis::msg::MessageTypeInfo* types = deixis::msg::AllMessageTypes(&count);
  const deixis::msg::MessageTypeInfo& t = types[(data[0] & 0x7f) % count];
  // The received sample lies in DDS's buffer: 8-aligned, like a copy of it here.
  std::vector<uint64_t> aligned((size - 1 + 7) / 8);
  std::memcpy(aligned.data(), data + 1, size - 1);
  const uint8_t* cdr = reinterpret_cast<const uint8_t*>(aligned.data());
  const uint8_t* msg = nullptr;
  size_t n = 0;
  if (data[0] & 0x80) {  // the variable-size envelope of topics between hosts: {length, bytes}
    if (!deixis::graph::dds::VariableEnvelopeMessage(cdr, size - 1, 2097152, &msg, &n)) return 0;
    if (msg < cdr + 8 || msg + n > cdr + size - 1) std::abort();
  } else {
    if ((cdr[1] & 1) != 1) return 0;  // not little endian: dropped
    if (!deixis::graph::dds::EnvelopeMessage(cdr + 4, size - 1 - 4, &msg, &n)) return 0;
    if (msg < cdr + 4 || msg + n > cdr + size - 1)
      std::abort();  // the envelope's check let it out of its bytes
  }
  deixis::graph::MessagePtr m;
  if (!deixis::graph::MessageFromView(t.name, msg, n, nullptr, &m).ok()) return 0;
  std::string json;
  (void)deixis::graph::MessageToJson(t.name, m->data(), &json);
  return 0;
}
