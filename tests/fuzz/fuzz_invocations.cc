// An operator's invocation log from a capture: the first byte is the operator's input count.
// Whatever decodes must encode back to the same entries.
#include <cstdlib>

#include "graph/invocation_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const size_t ports = data[0] % 9;
  std::vector<deixis::graph::Invocation> log;
  if (!deixis::graph::DecodeInvocations(data + 1, size - 1, ports, &log).ok()) return 0;
  deixis::graph::InvocationEncoder enc(ports);
  for (const auto& i : log) enc.Add(i);
  const std::vector<uint8_t> again = enc.Take();
  std::vector<deixis::graph::Invocation> back;
  if (!deixis::graph::DecodeInvocations(again.data(), again.size(), ports, &back).ok() ||
      back != log)
    std::abort();
  return 0;
}
