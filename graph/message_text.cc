#include "graph/message_text.h"

#include <flatbuffers/idl.h>
#include <flatbuffers/reflection.h>
#include <fmt/format.h>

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
    if (!msg::BinarySchema(type, &bfbs, &size))
      return InvalidArgument(fmt::format("no message type '{}'", type));
    auto p = std::make_unique<flatbuffers::Parser>();
    p->opts.strict_json = true;
    p->opts.indent_step = -1;
    p->opts.output_default_scalars_in_json = true;
    if (!p->Deserialize(bfbs, size))
      return Internal(fmt::format("the binary schema of {} does not load", type));
    it = parsers.emplace(std::string(type), std::move(p)).first;
  }
  out->clear();
  if (!flatbuffers::GenerateText(*it->second, data, out))
    return Internal(fmt::format("cannot print a {} as text", type));
  while (!out->empty() && (out->back() == '\n' || out->back() == ' ')) out->pop_back();
  return OkStatus();
}

bool SchemaIsSound(const uint8_t* bfbs, size_t size, std::string* why) {
  flatbuffers::Verifier v(bfbs, size);
  if (!reflection::VerifySchemaBuffer(v)) {
    *why = "the schema buffer does not verify";
    return false;
  }
  const reflection::Schema* s = reflection::GetSchema(bfbs);
  if (s->root_table() == nullptr || s->objects() == nullptr) {
    *why = "the schema has no root table";
    return false;
  }
  const int objects = static_cast<int>(s->objects()->size());
  const int enums = s->enums() ? static_cast<int>(s->enums()->size()) : 0;
  auto type_ok = [&](const reflection::Type* t, std::string* what) {
    if (t == nullptr) return *what = "a type is missing", false;
    // The raw bytes first: a base type outside the enum's values may not even be loaded as a
    // reflection::BaseType (flatbuffers' enum has no fixed underlying type), and every reflection
    // walk (the verifier's too) switches on it.
    const auto* raw = reinterpret_cast<const flatbuffers::Table*>(t);
    const int rb = raw->GetField<int8_t>(reflection::Type::VT_BASE_TYPE, 0);
    const int re = raw->GetField<int8_t>(reflection::Type::VT_ELEMENT, 0);
    if (rb < reflection::None || rb > reflection::MaxBaseType || re < reflection::None ||
        re > reflection::MaxBaseType)
      return *what = fmt::format("base type {} / element {} (flatbuffers has 0 to {})", rb, re,
                                 static_cast<int>(reflection::MaxBaseType)),
             false;
    const reflection::BaseType b = t->base_type();
    const reflection::BaseType e = t->element();
    const bool obj = b == reflection::Obj ||
                     ((b == reflection::Vector || b == reflection::Array) && e == reflection::Obj);
    const bool uni = b == reflection::Union || b == reflection::UType ||
                     ((b == reflection::Vector || b == reflection::Array) &&
                      (e == reflection::Union || e == reflection::UType));
    if (obj && !(t->index() >= 0 && t->index() < objects))
      return *what =
                 fmt::format("table or struct index {} (the schema has {})", t->index(), objects),
             false;
    if (uni && !(t->index() >= 0 && t->index() < enums))
      return *what = fmt::format("union index {} (the schema has {} enums)", t->index(), enums),
             false;
    if (!obj && !uni && t->index() >= enums)  // an enum-typed scalar, or -1
      return *what = fmt::format("enum index {} (the schema has {})", t->index(), enums), false;
    return true;
  };
  std::string what;
  for (const reflection::Object* o : *s->objects()) {
    if (o->fields() == nullptr) continue;
    for (const reflection::Field* f : *o->fields())
      if (!type_ok(f->type(), &what)) {
        *why = fmt::format("field {}.{} has {}", o->name() ? o->name()->str() : "?",
                           f->name() ? f->name()->str() : "?", what);
        return false;
      }
  }
  if (s->enums())
    for (const reflection::Enum* e : *s->enums()) {
      if (!type_ok(e->underlying_type(), &what)) {
        *why = fmt::format("enum {} has {}", e->name() ? e->name()->str() : "?", what);
        return false;
      }
      if (e->values())
        for (const reflection::EnumVal* ev : *e->values())
          if (ev->union_type() && !type_ok(ev->union_type(), &what)) {
            *why = fmt::format("union {} has {}", e->name() ? e->name()->str() : "?", what);
            return false;
          }
    }
  return true;
}

}  // namespace deixis::graph
