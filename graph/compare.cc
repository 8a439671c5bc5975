#include "graph/compare.h"

#include <flatbuffers/reflection.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace deixis::graph {

namespace {

using reflection::BaseType;

bool IsTimeField(const reflection::Field& f) {
  const std::string name = f.name()->str();
  return (f.type()->base_type() == BaseType::Long || f.type()->base_type() == BaseType::ULong) &&
         name.size() > 3 && name.compare(name.size() - 3, 3, "_ns") == 0;
}

bool IsInteger(BaseType t) { return t >= BaseType::UType && t <= BaseType::ULong; }
bool IsFloat(BaseType t) { return t == BaseType::Float || t == BaseType::Double; }

class Comparer {
 public:
  Comparer(const reflection::Schema& s, const CompareOptions& o) : s_(s), o_(o) {}

  std::optional<FieldDifference> Table(const flatbuffers::Table* a, const flatbuffers::Table* b,
                                       const reflection::Object& obj, const std::string& path) {
    if ((a == nullptr) != (b == nullptr))
      return Diff(path, a ? "present" : "absent", b ? "present" : "absent");
    if (a == nullptr) return std::nullopt;
    for (const auto* f : *obj.fields()) {
      const std::string p = path.empty() ? f->name()->str() : path + "." + f->name()->str();
      if (o_.skip_trace && p == "header.trace") continue;
      const BaseType t = f->type()->base_type();
      if (IsInteger(t)) {
        const int64_t x = flatbuffers::GetAnyFieldI(*a, *f), y = flatbuffers::GetAnyFieldI(*b, *f);
        if (Differs(*f, x, y)) return Diff(p, x, y);
      } else if (IsFloat(t)) {
        const double x = flatbuffers::GetAnyFieldF(*a, *f), y = flatbuffers::GetAnyFieldF(*b, *f);
        if (!Same(x, y)) return Diff(p, x, y);
      } else if (t == BaseType::String) {
        const auto* x = flatbuffers::GetFieldS(*a, *f);
        const auto* y = flatbuffers::GetFieldS(*b, *f);
        const std::string xs = x ? x->str() : "", ys = y ? y->str() : "";
        if (xs != ys || (x == nullptr) != (y == nullptr))
          return Diff(p, x ? "\"" + xs + "\"" : "absent", y ? "\"" + ys + "\"" : "absent");
      } else if (t == BaseType::Obj) {
        const reflection::Object& sub = *s_.objects()->Get(f->type()->index());
        if (sub.is_struct()) {
          const auto* x = flatbuffers::GetFieldStruct(*a, *f);
          const auto* y = flatbuffers::GetFieldStruct(*b, *f);
          if ((x == nullptr) != (y == nullptr))
            return Diff(p, x ? "present" : "absent", y ? "present" : "absent");
          if (x) {
            if (auto d = Struct(reinterpret_cast<const uint8_t*>(x),
                                reinterpret_cast<const uint8_t*>(y), sub, p))
              return d;
          }
        } else {
          if (auto d =
                  Table(flatbuffers::GetFieldT(*a, *f), flatbuffers::GetFieldT(*b, *f), sub, p))
            return d;
        }
      } else if (t == BaseType::Vector) {
        if (auto d = Vector(*a, *b, *f, p)) return d;
      }
      // Unions and arrays: the message schemas have none.
    }
    return std::nullopt;
  }

 private:
  std::optional<FieldDifference> Struct(const uint8_t* a, const uint8_t* b,
                                        const reflection::Object& obj, const std::string& path) {
    for (const auto* f : *obj.fields()) {
      const std::string p = path + "." + f->name()->str();
      const BaseType t = f->type()->base_type();
      const uint8_t *x = a + f->offset(), *y = b + f->offset();
      if (t == BaseType::Obj) {
        if (auto d = Struct(x, y, *s_.objects()->Get(f->type()->index()), p)) return d;
      } else if (IsInteger(t)) {
        const int64_t u = flatbuffers::GetAnyValueI(t, x), v = flatbuffers::GetAnyValueI(t, y);
        if (Differs(*f, u, v)) return Diff(p, u, v);
      } else if (IsFloat(t)) {
        const double u = flatbuffers::GetAnyValueF(t, x), v = flatbuffers::GetAnyValueF(t, y);
        if (!Same(u, v)) return Diff(p, u, v);
      }
    }
    return std::nullopt;
  }

  std::optional<FieldDifference> Vector(const flatbuffers::Table& a, const flatbuffers::Table& b,
                                        const reflection::Field& f, const std::string& path) {
    const auto* x = flatbuffers::GetFieldAnyV(a, f);
    const auto* y = flatbuffers::GetFieldAnyV(b, f);
    const size_t nx = x ? x->size() : 0, ny = y ? y->size() : 0;
    if (nx != ny) return Diff(path + ".length", static_cast<int64_t>(nx), static_cast<int64_t>(ny));
    const BaseType e = f.type()->element();
    for (size_t i = 0; i < nx; ++i) {
      const std::string p = fmt::format("{}[{}]", path, i);
      if (IsInteger(e)) {
        const int64_t u = flatbuffers::GetAnyVectorElemI(x, e, i),
                      v = flatbuffers::GetAnyVectorElemI(y, e, i);
        if (u != v) return Diff(p, u, v);
      } else if (IsFloat(e)) {
        const double u = flatbuffers::GetAnyVectorElemF(x, e, i),
                     v = flatbuffers::GetAnyVectorElemF(y, e, i);
        if (!Same(u, v)) return Diff(p, u, v);
      } else if (e == BaseType::String) {
        const auto* u = flatbuffers::GetAnyVectorElemPointer<const flatbuffers::String>(x, i);
        const auto* v = flatbuffers::GetAnyVectorElemPointer<const flatbuffers::String>(y, i);
        if (u->str() != v->str()) return Diff(p, "\"" + u->str() + "\"", "\"" + v->str() + "\"");
      } else if (e == BaseType::Obj) {
        const reflection::Object& sub = *s_.objects()->Get(f.type()->index());
        if (sub.is_struct()) {
          const uint8_t* base_x =
              reinterpret_cast<const uint8_t*>(x) + sizeof(flatbuffers::uoffset_t);
          const uint8_t* base_y =
              reinterpret_cast<const uint8_t*>(y) + sizeof(flatbuffers::uoffset_t);
          if (auto d = Struct(base_x + i * sub.bytesize(), base_y + i * sub.bytesize(), sub, p))
            return d;
        } else {
          if (auto d = Table(flatbuffers::GetAnyVectorElemPointer<const flatbuffers::Table>(x, i),
                             flatbuffers::GetAnyVectorElemPointer<const flatbuffers::Table>(y, i),
                             sub, p))
            return d;
        }
      }
    }
    return std::nullopt;
  }

  bool Differs(const reflection::Field& f, int64_t x, int64_t y) const {
    if (x == y) return false;
    if (o_.measure_times && IsTimeField(f)) {
      if (o_.max_time_shift_ns != nullptr)
        *o_.max_time_shift_ns = std::max<int64_t>(*o_.max_time_shift_ns, std::llabs(x - y));
      return false;
    }
    if (o_.time_tolerance_ns > 0 && IsTimeField(f)) return std::llabs(x - y) > o_.time_tolerance_ns;
    return true;
  }
  static bool Same(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }
  static FieldDifference Diff(const std::string& p, int64_t x, int64_t y) {
    return {p, std::to_string(x), std::to_string(y)};
  }
  static FieldDifference Diff(const std::string& p, double x, double y) {
    return {p, fmt::format("{:.9g}", x), fmt::format("{:.9g}", y)};
  }
  static FieldDifference Diff(const std::string& p, std::string x, std::string y) {
    return {p, std::move(x), std::move(y)};
  }

  const reflection::Schema& s_;
  const CompareOptions& o_;
};

}  // namespace

std::optional<FieldDifference> CompareMessages(const uint8_t* bfbs, const uint8_t* expected,
                                               const uint8_t* got, const CompareOptions& options) {
  const reflection::Schema* schema = reflection::GetSchema(bfbs);
  Comparer c(*schema, options);
  return c.Table(flatbuffers::GetAnyRoot(expected), flatbuffers::GetAnyRoot(got),
                 *schema->root_table(), "");
}

}  // namespace deixis::graph
