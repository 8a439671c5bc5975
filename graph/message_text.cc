#include "graph/message_text.h"

#include <fmt/format.h>
#include <flatbuffers/idl.h>

#include <map>
#include <memory>
#include <mutex>

#include "messages/schemas.h"

namespace deixis::graph {

Status MessageToJson(std::string_view type, const uint8_t* data, std::string* out) {
  // One parser per type, built once from the embedded schema.
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<flatbuffers::Parser>, std::less<>> parsers;
  std::lock_guard<std::mutex> lk(mu);
  auto it = parsers.find(type);
  if (it == parsers.end()) {
    const uint8_t* bfbs = nullptr;
    size_t size = 0;
    if (!msg::BinarySchema(type, &bfbs, &size)) return InvalidArgument(fmt::format("no message type '{}'", type));
    auto p = std::make_unique<flatbuffers::Parser>();
    p->opts.strict_json = true;
    p->opts.indent_step = -1;
    p->opts.output_default_scalars_in_json = true;
    if (!p->Deserialize(bfbs, size)) return Internal(fmt::format("the binary schema of {} does not load", type));
    it = parsers.emplace(std::string(type), std::move(p)).first;
  }
  out->clear();
  if (!flatbuffers::GenerateText(*it->second, data, out)) return Internal(fmt::format("cannot print a {} as text", type));
  while (!out->empty() && (out->back() == '\n' || out->back() == ' ')) out->pop_back();
  return OkStatus();
}

}  // namespace deixis::graph
