#include "graph/profile.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

#include "messages/messages.h"

namespace deixis::graph {

const char* ExecutorModeName(ExecutorMode m) {
  return m == ExecutorMode::kSingle ? "single" : "threaded";
}

std::string ProfileError::ToString() const {
  return fmt::format("{}:{}: {}", loc.file, loc.line, message);
}

std::string_view QueuePolicyName(QueuePolicy p) {
  return p == QueuePolicy::kBlock ? "block" : "keep_last";
}

int GraphSpec::OperatorIndex(const std::string& n) const {
  for (size_t i = 0; i < operators.size(); ++i)
    if (operators[i].name == n) return static_cast<int>(i);
  return -1;
}

TopicQos DefaultQos(std::string_view message_type) {
  TopicQos q;
  const msg::MessageTypeInfo* t = msg::FindMessageType(message_type);
  q.transient_local = t && t->latched;
  q.depth = q.transient_local ? 1 : 8;
  return q;
}

int GraphSpec::TopicIndex(std::string_view n) const {
  for (size_t i = 0; i < topics.size(); ++i)
    if (topics[i].name == n) return static_cast<int>(i);
  return -1;
}

namespace {

namespace fs = std::filesystem;

// A YAML node with the file it came from, so that every error can name FILE:LINE.
struct Src {
  YAML::Node node;
  std::string file;
  Loc loc() const { return {file, node.Mark().line + 1}; }
};

// The profile as written, before it is checked against the registry.
struct RawInput {
  std::string port;
  Src topic;  // scalar
  std::optional<Src> queue, policy, period_ms, back_edge;
  Loc loc;
  // Added by a deployment profile: allowed only from an `external:` topic (checked once all
  // files are read).
  bool added_by_deployment = false;
};
struct RawOperator {
  std::string name;
  Loc loc;
  std::optional<Src> type, doc, process, budget_ms;
  std::map<std::string, Src> params;  // value nodes; key loc == value loc line for flow maps
  std::map<std::string, Loc> param_key_locs;
  std::vector<RawInput> inputs;
  std::map<std::string, Src> outputs;
};
struct RawProfile {
  std::string file;
  std::string name;
  std::map<std::string, RawOperator> operators;
  std::vector<Src> end_to_end;
  std::map<std::string, Src> hosts, processes, external;
  std::optional<Src> default_process;
  std::optional<Src> executor;
  std::optional<Src> record;
  std::optional<Src> transport;
};

// Levenshtein distance, for "did you mean" lists (names are short).
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

class Loader {
 public:
  Loader(const Registry& reg, std::vector<ProfileError>* errors) : reg_(reg), errors_(errors) {}

  // At most kMaxErrors are kept, then one line that counts the rest: a profile of thousands of
  // broken operators must not print gigabytes (each missing-topic error used to list every topic).
  static constexpr size_t kMaxErrors = 100;
  void Error(const Loc& loc, std::string msg) {
    if (errors_->size() < kMaxErrors) {
      errors_->push_back({loc, std::move(msg)});
      return;
    }
    ++suppressed_;
    std::string note = fmt::format("{} more error{} not shown (the first {} are above)",
                                   suppressed_, suppressed_ == 1 ? "" : "s", kMaxErrors);
    if (errors_->size() == kMaxErrors)
      errors_->push_back({loc, std::move(note)});
    else
      errors_->back().message = std::move(note);
  }
  bool ErrorsFull() const { return errors_->size() >= kMaxErrors; }
  bool ok() const { return errors_->empty(); }

  // The keys of a mapping, in order, each with the line it is on; a key that is not a plain name
  // (`? [x, y]`) or that comes twice is reported (FILE:LINE) and left out.
  struct Entry {
    std::string key;
    Src value;
    Loc loc;
  };
  std::vector<Entry> Entries(const Src& map, std::string_view what) {
    std::vector<Entry> out;
    if (!map.node.IsMap()) return out;
    std::map<std::string, int> seen;
    for (auto it = map.node.begin(); it != map.node.end(); ++it) {
      const Loc loc{map.file, it->first.Mark().line + 1};
      if (!it->first.IsScalar()) {
        Error(loc,
              fmt::format("a key in {} must be a plain name, got '{}'", what, Dump(it->first)));
        continue;
      }
      std::string key = it->first.Scalar();
      if (auto [at, fresh] = seen.emplace(key, loc.line); !fresh) {
        Error(loc,
              fmt::format("'{}' is given twice in {} (first on line {})", key, what, at->second));
        continue;
      }
      out.push_back({std::move(key), {it->second, map.file}, loc});
    }
    return out;
  }

  // Checks that `map` has only keys from `allowed`; reports the others.
  void CheckKeys(const Src& map, std::initializer_list<std::string_view> allowed,
                 std::string_view what) {
    for (const Entry& e : Entries(map, what)) {
      const std::string& key = e.key;
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        Error(e.loc, fmt::format("unknown key '{}' in {} (allowed: {})", key, what, list));
      }
    }
  }

  // `transport: qos:`, per topic; every key is checked, the topic must exist.
  void ParseQos(const Src& qos, GraphSpec* g) {
    if (!IsMap(qos, "`transport: qos`")) return;
    for (const Entry& e : Entries(qos, "`transport: qos`")) {
      const std::string& topic = e.key;
      const Src& q = e.value;
      const int t = g->TopicIndex(topic);
      if (t < 0) {
        Error(e.loc,
              fmt::format("`transport: qos` names topic '{}', which no operator makes", topic));
        continue;
      }
      if (!IsMap(q, fmt::format("`transport: qos: {}`", topic))) continue;
      CheckKeys(q, {"reliability", "depth", "durability"},
                fmt::format("`transport: qos: {}`", topic));
      TopicQos v = DefaultQos(g->topics[t].type);
      if (q.node["reliability"]) {
        const auto r =
            Scalar<std::string>({q.node["reliability"], q.file}, "reliability", "a string", "");
        if (r != "reliable" && r != "best_effort")
          Error({q.file, q.node["reliability"].Mark().line + 1},
                fmt::format("reliability '{}': use reliable or best_effort", r));
        v.reliable = r != "best_effort";
      }
      if (q.node["durability"]) {
        const auto d =
            Scalar<std::string>({q.node["durability"], q.file}, "durability", "a string", "");
        if (d != "volatile" && d != "transient_local")
          Error({q.file, q.node["durability"].Mark().line + 1},
                fmt::format("durability '{}': use volatile or transient_local", d));
        v.transient_local = d == "transient_local";
      }
      if (q.node["depth"]) {
        const int64_t d = Scalar<int64_t>({q.node["depth"], q.file}, "depth", "an integer", 8);
        if (d < 1 || d > 1000)
          Error({q.file, q.node["depth"].Mark().line + 1},
                fmt::format("history depth {} is out of range [1, 1000]", d));
        v.depth = static_cast<int>(std::clamp<int64_t>(d, 1, 1000));
      }
      g->transport.qos[topic] = v;
    }
  }

  bool IsMap(const Src& s, std::string_view what) {
    if (s.node.IsMap()) return true;
    Error(s.loc(), fmt::format("{} must be a mapping", what));
    return false;
  }

  std::optional<Src> Child(const Src& s, const char* key) {
    if (!s.node.IsMap() || !s.node[key]) return std::nullopt;
    return Src{s.node[key], s.file};
  }

  bool ReadFile(const std::string& path, int depth, RawProfile* raw) {
    if (depth > 4) {
      Error({path, 0}, "`extends` is nested more than 4 deep (a loop of extends?)");
      return false;
    }
    YAML::Node root;
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      Error({path, 0}, "is a folder, not a profile file");
      return false;
    }
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      Error({path, 0}, "cannot open the profile file");
      return false;
    } catch (const YAML::ParserException& e) {
      Error({path, e.mark.line + 1}, fmt::format("YAML syntax error: {}", e.msg));
      return false;
    } catch (const std::exception& e) {
      Error({path, 0}, fmt::format("cannot read the profile file: {}", e.what()));
      return false;
    }
    Src top{root, path};
    if (!root.IsMap()) {
      Error({path, root.IsNull() ? 0 : root.Mark().line + 1}, "a profile must be a YAML mapping");
      return false;
    }
    const bool deployment = static_cast<bool>(root["extends"]);
    CheckKeys(top,
              {"extends", "name", "description", "operators", "deadlines", "hosts", "processes",
               "placement", "external", "executor", "record", "transport"},
              "a profile");
    if (deployment) {
      Src ext{root["extends"], path};
      fs::path base = fs::path(path).parent_path() / ext.node.as<std::string>("");
      if (!ReadFile(base.string(), depth + 1, raw)) {
        Error(ext.loc(), fmt::format("while loading the base profile '{}'", base.string()));
        return false;
      }
    }
    raw->file = path;
    if (auto n = Child(top, "name")) raw->name = n->node.as<std::string>("");
    if (auto ops = Child(top, "operators")) {
      if (IsMap(*ops, "`operators`")) ReadOperators(*ops, deployment, raw);
    } else if (!deployment) {
      Error({path, 1}, "a profile needs an `operators:` section");
    }
    if (auto d = Child(top, "deadlines")) {
      if (IsMap(*d, "`deadlines`")) {
        CheckKeys(*d, {"end_to_end"}, "`deadlines`");
        if (auto e2e = Child(*d, "end_to_end")) {
          if (!e2e->node.IsSequence()) {
            Error(e2e->loc(), "`end_to_end` must be a list of {name, from, to, budget_ms}");
          } else {
            raw->end_to_end.clear();  // a deployment's list replaces the base's
            for (const auto& item : e2e->node) raw->end_to_end.push_back({item, path});
          }
        }
      }
    }
    if (auto h = Child(top, "hosts")) {
      if (IsMap(*h, "`hosts`"))
        for (const Entry& e : Entries(*h, "`hosts`")) raw->hosts[e.key] = e.value;
    }
    if (auto p = Child(top, "processes")) {
      if (IsMap(*p, "`processes`"))
        for (const Entry& e : Entries(*p, "`processes`")) raw->processes[e.key] = e.value;
    }
    if (auto x = Child(top, "external")) {
      if (IsMap(*x, "`external`"))
        for (const Entry& e : Entries(*x, "`external`")) raw->external[e.key] = e.value;
    }
    if (auto pl = Child(top, "placement")) {
      if (IsMap(*pl, "`placement`")) {
        CheckKeys(*pl, {"default"}, "`placement`");
        if (auto d = Child(*pl, "default")) raw->default_process = d;
      }
    }
    if (auto ex = Child(top, "executor")) raw->executor = ex;
    if (auto rec = Child(top, "record")) raw->record = rec;
    if (auto tr = Child(top, "transport")) raw->transport = tr;
    return true;
  }

  void ReadOperators(const Src& ops, bool deployment, RawProfile* raw) {
    for (const Entry& e : Entries(ops, "`operators`")) {
      const std::string& name = e.key;
      const Src& body = e.value;
      const Loc& key_loc = e.loc;
      auto existing = raw->operators.find(name);
      if (deployment && existing == raw->operators.end()) {
        Error(key_loc, fmt::format("operator '{}' is not in the base profile: a deployment profile "
                                   "places and tunes operators, it never adds one",
                                   name));
        continue;
      }
      if (!IsMap(body, fmt::format("operator '{}'", name))) continue;
      RawOperator& op = raw->operators[name];
      if (!deployment) {
        op.name = name;
        op.loc = key_loc;
        CheckKeys(body, {"type", "doc", "params", "inputs", "outputs", "process", "budget_ms"},
                  fmt::format("operator '{}'", name));
      } else {
        CheckKeys(body, {"params", "inputs", "process", "budget_ms"},
                  fmt::format("operator '{}' of a deployment profile (it may change params, "
                              "process, budget_ms and the inputs' queue, policy and period_ms)",
                              name));
      }
      if (auto v = Child(body, "type")) op.type = v;
      if (auto v = Child(body, "doc")) op.doc = v;
      if (auto v = Child(body, "process")) op.process = v;
      if (auto v = Child(body, "budget_ms")) op.budget_ms = v;
      if (auto params = Child(body, "params")) {
        if (IsMap(*params, fmt::format("params of '{}'", name)))
          for (const Entry& p : Entries(*params, fmt::format("params of '{}'", name))) {
            op.params[p.key] = p.value;
            op.param_key_locs[p.key] = p.loc;
          }
      }
      if (auto outs = Child(body, "outputs")) {
        if (IsMap(*outs, fmt::format("outputs of '{}'", name)))
          for (const Entry& o : Entries(*outs, fmt::format("outputs of '{}'", name)))
            op.outputs[o.key] = o.value;
      }
      if (auto ins = Child(body, "inputs")) {
        if (IsMap(*ins, fmt::format("inputs of '{}'", name))) ReadInputs(*ins, deployment, &op);
      }
    }
  }

  void ReadInputs(const Src& ins, bool deployment, RawOperator* op) {
    for (const Entry& e : Entries(ins, fmt::format("inputs of '{}'", op->name))) {
      const std::string& port = e.key;
      const Src& v = e.value;
      const Loc& loc = e.loc;
      RawInput* in = nullptr;
      for (auto& existing : op->inputs)
        if (existing.port == port) in = &existing;
      if (deployment && in != nullptr) {
        if (!v.node.IsMap()) {
          Error(loc, fmt::format("input '{}.{}': a deployment profile may only set queue, policy "
                                 "and period_ms here, not the topic",
                                 op->name, port));
          continue;
        }
        CheckKeys(v, {"queue", "policy", "period_ms"},
                  fmt::format("input '{}.{}' of a deployment profile", op->name, port));
      } else {
        // A deployment adds no edge between operators; it may connect an input to a topic that a
        // program outside the graph writes (`external:`, checked in ReadOperator).
        if (deployment && !(v.node.IsMap() && v.node["topic"])) {
          Error(loc, fmt::format("input '{}.{}' is not in the base profile: a deployment profile "
                                 "never adds an edge (it may connect an input to an `external:` "
                                 "topic, with `topic:`)",
                                 op->name, port));
          continue;
        }
        op->inputs.push_back({});
        in = &op->inputs.back();
        in->port = port;
        in->loc = loc;
        in->added_by_deployment = deployment;
        if (v.node.IsScalar()) {
          in->topic = v;
          continue;
        }
        if (!IsMap(v, fmt::format("input '{}.{}'", op->name, port))) continue;
        CheckKeys(v, {"topic", "queue", "policy", "period_ms", "back_edge"},
                  fmt::format("input '{}.{}'", op->name, port));
        if (auto t = Child(v, "topic")) {
          in->topic = *t;
        } else {
          Error(loc, fmt::format("input '{}.{}' needs a `topic:`", op->name, port));
          in->topic = {YAML::Node(""), ins.file};
        }
        if (auto b = Child(v, "back_edge")) in->back_edge = b;
      }
      if (auto q = Child(v, "queue")) in->queue = q;
      if (auto p = Child(v, "policy")) in->policy = p;
      if (auto p = Child(v, "period_ms")) in->period_ms = p;
    }
  }

  // Reads a scalar of type T; reports and returns `fallback` when it is not one.
  template <typename T>
  T Scalar(const Src& s, std::string_view what, std::string_view expected, T fallback) {
    try {
      if (!s.node.IsScalar()) throw YAML::BadConversion(s.node.Mark());
      return s.node.as<T>();
    } catch (const YAML::Exception&) {
      Error(s.loc(), fmt::format("{} must be {}, got '{}'", what, expected, Dump(s.node)));
      return fallback;
    }
  }

  static std::string Dump(const YAML::Node& n) {
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }

  // A duration in milliseconds, bounded: at least `min_ms` (a period of a microsecond passes a
  // positivity test and then burns a core on misses) and at most a day (1e13 would silently
  // disable a deadline, 1e300 overflows nanoseconds).
  int64_t Millis(const Src& s, std::string_view what, double min_ms = 0.001) {
    constexpr double kMaxMs = 86'400'000.0;
    double ms = Scalar<double>(s, what, "a number of milliseconds", 0.0);
    if (!std::isfinite(ms) || ms < min_ms || ms > kMaxMs) {
      Error(s.loc(),
            fmt::format("{} must be a number of milliseconds in [{}, {}] (a day), got '{}'", what,
                        min_ms, kMaxMs, Dump(s.node)));
      return 0;
    }
    return static_cast<int64_t>(std::llround(ms * 1e6));
  }

  std::optional<ParamValue> ParseParam(const ParamSpec& spec, const Src& s, const std::string& op) {
    std::string what = fmt::format("parameter '{}' of '{}'", spec.name, op);
    switch (spec.type) {
      case ParamType::kBool: {
        if (!s.node.IsScalar()) break;
        std::string v = s.node.as<std::string>();
        if (v == "true") return ParamValue{true};
        if (v == "false") return ParamValue{false};
        break;
      }
      case ParamType::kInt: {
        if (!s.node.IsScalar()) break;
        try {
          int64_t v = s.node.as<int64_t>();
          if (v < spec.min || v > spec.max) {
            Error(s.loc(), fmt::format("{} = {} is out of range [{}, {}]{}", what, v, spec.min,
                                       spec.max, spec.unit.empty() ? "" : " " + spec.unit));
            return std::nullopt;
          }
          return ParamValue{v};
        } catch (const YAML::Exception&) {
          break;
        }
      }
      case ParamType::kDouble: {
        if (!s.node.IsScalar()) break;
        try {
          double v = s.node.as<double>();
          if (!std::isfinite(v) || v < spec.min || v > spec.max) {
            Error(s.loc(),
                  fmt::format("{} = {} is out of range [{}, {}]{}", what, Dump(s.node), spec.min,
                              spec.max, spec.unit.empty() ? "" : " " + spec.unit));
            return std::nullopt;
          }
          return ParamValue{v};
        } catch (const YAML::Exception&) {
          break;
        }
      }
      case ParamType::kString: {
        if (!s.node.IsScalar()) break;
        std::string v = s.node.as<std::string>();
        if (spec.is_path && !v.empty() && fs::path(v).is_relative())
          v = (fs::path(s.file).parent_path() / v).lexically_normal().string();
        if (!spec.choices.empty() &&
            std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
          Error(s.loc(),
                fmt::format("{} = '{}' is not one of: {}", what, v, fmt::join(spec.choices, ", ")));
          return std::nullopt;
        }
        return ParamValue{v};
      }
    }
    Error(s.loc(),
          fmt::format("{} must be a {}, got '{}'", what, ParamTypeName(spec.type), Dump(s.node)));
    return std::nullopt;
  }

  void Build(const RawProfile& raw, GraphSpec* g) {
    g->file = raw.file;
    g->name = raw.name.empty() ? fs::path(raw.file).stem().string() : raw.name;
    const std::string default_process = ReadPlacement(raw, g);
    for (const auto& [topic, src] : raw.external) external_.insert(topic);
    // Operators, sorted by name (std::map order).
    for (const auto& [name, r] : raw.operators) ReadOperator(name, r, default_process, g);
    if (!ok()) return;
    BuildTopics(raw, g);
    if (!ok()) return;
    Order(g);
    ReadEndToEnd(raw, g);
    ReadExecutor(raw, g);
    ReadTransport(raw, g);
    ReadRecord(raw, g);
    if (!g->end_to_end.empty() && !g->executor.trace)
      Error(g->end_to_end[0].loc,
            "end_to_end deadlines follow the header trace: they need "
            "`executor: {trace: true}`");
  }

  // `hosts:`, `processes:` and `placement:`; returns the process of an operator without `process:`.
  // With no hosts and no processes declared, everything runs in process `main` on `localhost`.
  std::string ReadPlacement(const RawProfile& raw, GraphSpec* g) {
    for (const auto& [name, s] : raw.hosts) {
      HostSpec h{name, "", s.loc()};
      if (s.node.IsMap()) {
        CheckKeys(s, {"address"}, fmt::format("host '{}'", name));
        if (s.node["address"])
          h.address = Scalar<std::string>({s.node["address"], s.file}, "address", "a string", "");
      } else if (!s.node.IsNull()) {
        Error(s.loc(), fmt::format("host '{}' must be a mapping like {{address: 10.0.0.2}}", name));
      }
      g->hosts.push_back(h);
    }
    for (const auto& [name, s] : raw.processes) {
      ProcessSpec p{name, "", s.loc()};
      if (s.node.IsMap() && s.node["host"]) {
        CheckKeys(s, {"host"}, fmt::format("process '{}'", name));
        p.host = Scalar<std::string>({s.node["host"], s.file}, "host", "a string", "");
      } else {
        Error(s.loc(), fmt::format("process '{}' must name its host: {{host: NAME}}", name));
      }
      g->processes.push_back(p);
    }
    if (g->hosts.empty() && g->processes.empty()) {
      g->hosts.push_back({"localhost", "127.0.0.1", {raw.file, 0}});
      g->processes.push_back({"main", "localhost", {raw.file, 0}});
    }
    std::string default_process;
    if (raw.default_process) {
      default_process =
          Scalar<std::string>(*raw.default_process, "placement.default", "a string", "");
    } else if (g->processes.size() == 1) {
      default_process = g->processes[0].name;
    }
    for (const auto& p : g->processes) {
      bool found = false;
      for (const auto& h : g->hosts) found |= h.name == p.host;
      if (!found && !p.host.empty())
        Error(p.loc, fmt::format("process '{}' is on host '{}', which is not declared under "
                                 "`hosts:`",
                                 p.name, p.host));
    }
    return default_process;
  }

  // One operator of `operators:`, checked against its type's contract, and its process.
  void ReadOperator(const std::string& name, const RawOperator& r,
                    const std::string& default_process, GraphSpec* g) {
    OperatorSpec op;
    op.name = name;
    op.loc = r.loc;
    if (!r.type) {
      Error(r.loc, fmt::format("operator '{}' needs a `type:` (see `deixis describe`)", name));
      return;
    }
    op.type = Scalar<std::string>(*r.type, "type", "an operator type name", "");
    const Contract* c = reg_.Find(op.type);
    if (c == nullptr) {
      std::vector<std::string> known;
      for (const Contract* k : reg_.All()) known.push_back(k->type);
      Error(r.type->loc(), fmt::format("unknown operator type '{}' (registered: {})", op.type,
                                       fmt::join(known, ", ")));
      return;
    }
    if (r.doc) op.doc = Scalar<std::string>(*r.doc, "doc", "a string", "");
    ReadParams(c, r, name, &op);
    WireInputs(c, r, name, &op);
    WireOutputs(c, r, name, &op);
    if (r.budget_ms) op.budget_ns = Millis(*r.budget_ms, fmt::format("budget_ms of '{}'", name));
    op.process = r.process ? Scalar<std::string>(*r.process, "process", "a process name", "")
                           : default_process;
    bool placed = false;
    for (const auto& p : g->processes) placed |= p.name == op.process;
    if (!placed) {
      Loc l = r.process ? r.process->loc() : r.loc;
      if (op.process.empty()) {
        Error(l, fmt::format("operator '{}' is in no process: give it `process:` or set "
                             "`placement: {{default: PROCESS}}`",
                             name));
      } else {
        Error(l, fmt::format("operator '{}' is placed in process '{}', which is on no host: "
                             "declare it under `processes:` with its host",
                             name, op.process));
      }
    }
    g->operators.push_back(std::move(op));
  }

  // Every declared parameter gets a value (its default unless given); an undeclared one is an
  // error naming those that are.
  void ReadParams(const Contract* c, const RawOperator& r, const std::string& name,
                  OperatorSpec* op) {
    std::map<std::string, ParamValue> values;
    for (const auto& spec : c->params) values[spec.name] = spec.default_value;
    for (const auto& [key, s] : r.params) {
      const ParamSpec* spec = c->FindParam(key);
      if (spec == nullptr) {
        std::vector<std::string> known;
        for (const auto& p : c->params) known.push_back(p.name);
        Error(r.param_key_locs.at(key),
              fmt::format("unknown parameter '{}' for operator type '{}' (parameters: {})", key,
                          op->type,
                          known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
        continue;
      }
      if (auto v = ParseParam(*spec, s, name)) values[key] = *v;
    }
    op->params = Params(std::move(values));
  }

  // Each declared input wired exactly once (an optional one may be left out).
  void WireInputs(const Contract* c, const RawOperator& r, const std::string& name,
                  OperatorSpec* op) {
    for (const auto& ri : r.inputs) {
      if (c->InputIndex(ri.port) < 0) {
        std::vector<std::string> ports;
        for (const auto& p : c->inputs) ports.push_back(p.name);
        Error(ri.loc,
              fmt::format("operator type '{}' has no input '{}' (inputs: {})", op->type, ri.port,
                          ports.empty() ? "none" : fmt::format("{}", fmt::join(ports, ", "))));
      }
    }
    for (const auto& port : c->inputs) {
      const RawInput* ri = nullptr;
      for (const auto& x : r.inputs)
        if (x.port == port.name) ri = &x;
      if (ri == nullptr && port.optional) continue;
      if (ri == nullptr) {
        Error(r.loc, fmt::format("input '{}' ({}) of operator '{}' is not wired: add it under "
                                 "`inputs:` with the topic it reads",
                                 port.name, port.type, name));
        continue;
      }
      InputSpec in;
      in.port = port.name;
      in.loc = ri->loc;
      in.topic = Scalar<std::string>(
          ri->topic, fmt::format("topic of input '{}.{}'", name, port.name), "a topic name", "");
      if (ri->added_by_deployment && !external_.count(in.topic))
        Error(ri->loc, fmt::format("input '{}.{}' is not in the base profile: a deployment "
                                   "profile may add an input only from an `external:` topic, and "
                                   "'{}' is none",
                                   name, port.name, in.topic));
      if (ri->queue) {
        int64_t q = Scalar<int64_t>(*ri->queue, "queue", "an integer", 8);
        if (q < 1 || q > 4096)
          Error(ri->queue->loc(),
                fmt::format("queue of '{}.{}' = {} is out of range [1, 4096]", name, port.name, q));
        in.queue = static_cast<int>(std::clamp<int64_t>(q, 1, 4096));
      }
      if (ri->policy) {
        std::string p = Scalar<std::string>(*ri->policy, "policy", "keep_last or block", "");
        if (p == "block") {
          in.policy = QueuePolicy::kBlock;
        } else if (p != "keep_last") {
          Error(ri->policy->loc(), fmt::format("policy of '{}.{}' = '{}': use keep_last or block",
                                               name, port.name, p));
        }
      }
      if (ri->period_ms)
        in.period_ns =
            Millis(*ri->period_ms, fmt::format("period_ms of '{}.{}'", name, port.name), 0.1);
      if (ri->back_edge)
        in.back_edge = Scalar<bool>(*ri->back_edge, "back_edge", "true or false", false);
      if (in.back_edge && in.policy == QueuePolicy::kBlock)
        Error(ri->loc, fmt::format("input '{}.{}' is a back edge with policy block, which can "
                                   "deadlock the loop: use keep_last",
                                   name, port.name));
      op->inputs.push_back(std::move(in));
    }
  }

  // A declared output not wired gets the topic "<operator>.<port>".
  void WireOutputs(const Contract* c, const RawOperator& r, const std::string& name,
                   OperatorSpec* op) {
    for (const auto& [port, s] : r.outputs) {
      if (c->OutputIndex(port) < 0) {
        std::vector<std::string> ports;
        for (const auto& p : c->outputs) ports.push_back(p.name);
        Error(s.loc(),
              fmt::format("operator type '{}' has no output '{}' (outputs: {})", op->type, port,
                          ports.empty() ? "none" : fmt::format("{}", fmt::join(ports, ", "))));
      }
    }
    for (const auto& port : c->outputs) {
      OutputSpec out{port.name, name + "." + port.name, r.loc};
      auto it = r.outputs.find(port.name);
      if (it != r.outputs.end()) {
        out.topic = Scalar<std::string>(it->second, "output topic", "a topic name", out.topic);
        out.loc = it->second.loc();
      }
      op->outputs.push_back(std::move(out));
    }
  }

  // `end_to_end:` deadlines, each between two topics of the graph.
  void ReadEndToEnd(const RawProfile& raw, GraphSpec* g) {
    for (const auto& s : raw.end_to_end) {
      EndToEndSpec e;
      e.loc = s.loc();
      if (!IsMap(s, "an end_to_end deadline")) continue;
      CheckKeys(s, {"name", "from", "to", "budget_ms"}, "an end_to_end deadline");
      for (const char* k : {"name", "from", "to", "budget_ms"})
        if (!s.node[k]) Error(e.loc, fmt::format("an end_to_end deadline needs `{}:`", k));
      if (!ok()) continue;
      e.name = Scalar<std::string>({s.node["name"], s.file}, "name", "a string", "");
      e.from = Scalar<std::string>({s.node["from"], s.file}, "from", "a topic", "");
      e.to = Scalar<std::string>({s.node["to"], s.file}, "to", "a topic", "");
      e.budget_ns = Millis({s.node["budget_ms"], s.file}, "budget_ms");
      for (const std::string* t : {&e.from, &e.to})
        if (g->TopicIndex(*t) < 0)
          Error(e.loc, fmt::format("end_to_end deadline '{}' names topic '{}', which no operator "
                                   "produces",
                                   e.name, *t));
      g->end_to_end.push_back(e);
    }
  }

  // `executor:`.
  void ReadExecutor(const RawProfile& raw, GraphSpec* g) {
    if (raw.executor) {
      const Src& ex = *raw.executor;
      if (IsMap(ex, "`executor`")) {
        CheckKeys(ex, {"mode", "trace", "seed", "duration_s"}, "`executor`");
        if (ex.node["mode"]) {
          const std::string mode =
              Scalar<std::string>({ex.node["mode"], ex.file}, "mode", "a string", "");
          if (mode == "threaded")
            g->executor.mode = ExecutorMode::kThreaded;
          else if (mode == "single")
            g->executor.mode = ExecutorMode::kSingle;
          else
            Error({ex.file, ex.node["mode"].Mark().line + 1},
                  fmt::format("executor mode '{}': use threaded or single", mode));
        }
        if (ex.node["trace"])
          g->executor.trace =
              Scalar<bool>({ex.node["trace"], ex.file}, "trace", "true or false", true);
        if (ex.node["seed"])
          g->executor.seed = Scalar<uint64_t>({ex.node["seed"], ex.file}, "seed", "an integer", 1);
        if (ex.node["duration_s"]) {
          const Src d{ex.node["duration_s"], ex.file};
          g->executor.duration_s = Scalar<double>(d, "duration_s", "a number", 0);
          if (!std::isfinite(g->executor.duration_s) || g->executor.duration_s < 0 ||
              g->executor.duration_s > 1e7) {
            Error(d.loc(),
                  fmt::format("duration_s must be a number of seconds in [0, 1e7], got '{}'",
                              Dump(d.node)));
            g->executor.duration_s = 0;
          }
        }
      }
    }
  }

  // `transport:`.
  void ReadTransport(const RawProfile& raw, GraphSpec* g) {
    g->transport.system = g->name;
    if (raw.transport) {
      const Src& tr = *raw.transport;
      if (IsMap(tr, "`transport`")) {
        CheckKeys(
            tr,
            {"domain", "system", "shared_memory", "multicast", "qos", "roudi_config", "security"},
            "`transport`");
        if (tr.node["security"]) {
          const auto c =
              Scalar<std::string>({tr.node["security"], tr.file}, "security", "a folder", "");
          g->transport.security =
              c.empty() || fs::path(c).is_absolute()
                  ? c
                  : (fs::path(tr.file).parent_path() / c).lexically_normal().string();
        }
        if (tr.node["roudi_config"]) {
          const auto c =
              Scalar<std::string>({tr.node["roudi_config"], tr.file}, "roudi_config", "a file", "");
          g->transport.roudi_config =
              c.empty() || fs::path(c).is_absolute()
                  ? c
                  : (fs::path(tr.file).parent_path() / c).lexically_normal().string();
        }
        if (tr.node["domain"]) {
          const int64_t d =
              Scalar<int64_t>({tr.node["domain"], tr.file}, "domain", "an integer", 0);
          if (d < 0 || d > 230)
            Error({tr.file, tr.node["domain"].Mark().line + 1},
                  fmt::format("DDS domain {} is out of range [0, 230]", d));
          g->transport.domain = static_cast<uint32_t>(std::clamp<int64_t>(d, 0, 230));
        }
        if (tr.node["system"])
          g->transport.system =
              Scalar<std::string>({tr.node["system"], tr.file}, "system", "a name", g->name);
        if (tr.node["shared_memory"])
          g->transport.shared_memory = Scalar<bool>({tr.node["shared_memory"], tr.file},
                                                    "shared_memory", "true or false", true);
        if (tr.node["multicast"])
          g->transport.multicast =
              Scalar<bool>({tr.node["multicast"], tr.file}, "multicast", "true or false", false);
        if (tr.node["qos"]) ParseQos({tr.node["qos"], tr.file}, g);
      }
    }
  }

  // `record:`.
  void ReadRecord(const RawProfile& raw, GraphSpec* g) {
    if (raw.record) {
      const Src& rec = *raw.record;
      if (IsMap(rec, "`record`")) {
        CheckKeys(rec, {"topics", "out", "visualize", "invocations"}, "`record`");
        if (rec.node["visualize"])
          g->record.visualize =
              Scalar<bool>({rec.node["visualize"], rec.file}, "visualize", "true or false", false);
        if (rec.node["invocations"])
          g->record.invocations = Scalar<bool>({rec.node["invocations"], rec.file}, "invocations",
                                               "true or false", true);
        g->record.enabled = true;
        if (!rec.node["out"]) {
          Error(rec.loc(), "`record` needs `out:`, the capture file to write");
        } else {
          const std::string out =
              Scalar<std::string>({rec.node["out"], rec.file}, "out", "a path", "");
          g->record.out =
              fs::path(out).is_absolute()
                  ? out
                  : (fs::path(rec.file).parent_path() / out).lexically_normal().string();
        }
        if (auto t = rec.node["topics"]) {
          if (!t.IsSequence()) {
            Error({rec.file, t.Mark().line + 1}, "`record: topics` must be a list of topic names");
          } else {
            for (const auto& name : t) {
              const std::string topic = name.as<std::string>("");
              if (g->TopicIndex(topic) < 0)
                Error({rec.file, name.Mark().line + 1},
                      fmt::format("`record` names topic '{}', which no operator produces", topic));
              g->record.topics.push_back(topic);
            }
          }
        }
      }
    }
  }

  // `external: {TOPIC: {type: T, host: H}}`: topics that a program outside the graph writes.
  // The host may be left out when the profile has one.
  void ReadExternal(const RawProfile& raw, const GraphSpec& g,
                    std::map<std::string, TopicSpec>* topics, std::map<std::string, Loc>* locs) {
    for (const auto& [name, s] : raw.external) {
      const std::string what = fmt::format("external topic '{}'", name);
      if (!s.node.IsMap() || !s.node["type"]) {
        Error(s.loc(),
              fmt::format("{} must be a mapping like {{type: BodyFrame, host: local}}", what));
        continue;
      }
      CheckKeys(s, {"type", "host"}, what);
      TopicSpec t;
      t.name = name;
      t.type = Scalar<std::string>({s.node["type"], s.file}, "type", "a message type name", "");
      if (msg::FindMessageType(t.type) == nullptr) {
        size_t n = 0;
        const msg::MessageTypeInfo* all = msg::AllMessageTypes(&n);
        std::vector<std::string> names;
        for (size_t i = 0; i < n; ++i) names.emplace_back(all[i].name);
        Error(s.loc(), fmt::format("{}: '{}' is no message type ({})", what, t.type,
                                   fmt::join(names, ", ")));
        continue;
      }
      if (s.node["host"]) {
        t.external_host = Scalar<std::string>({s.node["host"], s.file}, "host", "a string", "");
        bool found = false;
        for (const auto& h : g.hosts) found |= h.name == t.external_host;
        if (!found) {
          Error(s.loc(), fmt::format("{} is written from host '{}', which is not declared under "
                                     "`hosts:`",
                                     what, t.external_host));
          continue;
        }
      } else if (g.hosts.size() == 1) {
        t.external_host = g.hosts[0].name;
      } else {
        Error(s.loc(),
              fmt::format("{} must say the host it is written from: {{host: NAME}}", what));
        continue;
      }
      if (name == kDeadlineTopic || name == kHealthTopic) {
        Error(s.loc(), fmt::format("{} is the runtime's own topic", what));
        continue;
      }
      (*locs)[name] = s.loc();
      (*topics)[name] = std::move(t);
    }
  }

  // Who writes a topic, for error messages.
  std::string ProducerName(const GraphSpec& g, const TopicSpec& t, const Loc& loc) const {
    if (t.external())
      return fmt::format("a program outside deixis (`external:` at {}:{})", loc.file, loc.line);
    if (t.producer < 0) return "the runtime";
    return fmt::format("'{}.{}' at {}:{}", g.operators[t.producer].name,
                       g.operators[t.producer].outputs[t.producer_port].port, loc.file, loc.line);
  }

  void BuildTopics(const RawProfile& raw, GraphSpec* g) {
    std::map<std::string, TopicSpec> topics;
    topics[std::string(kDeadlineTopic)] = {
        std::string(kDeadlineTopic), "DeadlineMiss", -1, -1, {}, {}};
    topics[std::string(kHealthTopic)] = {std::string(kHealthTopic), "HealthEvent", -1, -1, {}, {}};
    std::map<std::string, Loc> producer_loc;
    ReadExternal(raw, *g, &topics, &producer_loc);
    for (size_t i = 0; i < g->operators.size(); ++i) {
      const OperatorSpec& op = g->operators[i];
      const Contract* c = reg_.Find(op.type);
      for (size_t k = 0; k < op.outputs.size(); ++k) {
        const OutputSpec& out = op.outputs[k];
        auto it = topics.find(out.topic);
        if (it != topics.end()) {
          const std::string other = ProducerName(*g, it->second, producer_loc[out.topic]);
          Error(out.loc, fmt::format("topic '{}' has two producers: '{}.{}' and {}; give one of "
                                     "them another topic",
                                     out.topic, op.name, out.port, other));
          continue;
        }
        topics[out.topic] = {
            out.topic, c->outputs[k].type, static_cast<int>(i), static_cast<int>(k), {}, {}};
        producer_loc[out.topic] = out.loc;
      }
    }
    for (size_t i = 0; i < g->operators.size(); ++i) {
      const OperatorSpec& op = g->operators[i];
      const Contract* c = reg_.Find(op.type);
      for (size_t k = 0; k < op.inputs.size(); ++k) {
        const InputSpec& in = op.inputs[k];
        auto it = topics.find(in.topic);
        if (it == topics.end()) {
          if (ErrorsFull()) {  // counted, not formatted
            Error(in.loc, "");
            continue;
          }
          // The closest names first (a typo), at most eight of them.
          std::vector<std::pair<size_t, std::string>> names;
          for (const auto& [n, t] : topics) names.push_back({EditDistance(n, in.topic), n});
          std::sort(names.begin(), names.end());
          std::string listed;
          for (size_t j = 0; j < names.size() && j < 8; ++j)
            listed += (j ? ", " : "") + names[j].second;
          if (names.size() > 8) listed += fmt::format(", and {} more", names.size() - 8);
          Error(in.loc, fmt::format("input '{}.{}' reads topic '{}', which no operator produces "
                                    "(topics: {})",
                                    op.name, in.port, in.topic, listed));
          continue;
        }
        if (it->second.producer < 0 && !it->second.external() && in.policy == QueuePolicy::kBlock) {
          // The runtime publishes health from every thread while holding one lock: a blocking
          // reader of it could stall (or, if it reports trouble itself, deadlock) the graph.
          Error(in.loc,
                fmt::format("input '{}.{}' reads the runtime's topic '{}' with policy block: "
                            "use keep_last",
                            op.name, in.port, in.topic));
          continue;
        }
        const std::string& want = c->inputs[c->InputIndex(in.port)].type;
        if (it->second.type != want) {
          const std::string who = ProducerName(*g, it->second, producer_loc[in.topic]);
          Error(in.loc, fmt::format("message-type mismatch: input '{}.{}' expects {} but topic "
                                    "'{}' carries {} (produced by {})",
                                    op.name, in.port, want, in.topic, it->second.type, who));
          continue;
        }
        it->second.consumers.push_back({static_cast<int>(i), static_cast<int>(k)});
      }
    }
    for (auto& [n, t] : topics) g->topics.push_back(std::move(t));
  }

  // Topological order over the edges that are not declared back edges (Kahn, ties by name).
  void Order(GraphSpec* g) {
    const int n = static_cast<int>(g->operators.size());
    std::vector<std::vector<int>> succ(n);
    std::vector<int> indeg(n, 0);
    for (const auto& t : g->topics) {
      if (t.producer < 0) continue;
      for (const auto& c : t.consumers) {
        if (g->operators[c.op].inputs[c.port].back_edge) continue;
        succ[t.producer].push_back(c.op);
        ++indeg[c.op];
      }
    }
    std::set<int> ready;
    for (int i = 0; i < n; ++i)
      if (indeg[i] == 0) ready.insert(i);
    while (!ready.empty()) {
      int i = *ready.begin();
      ready.erase(ready.begin());
      g->topo_order.push_back(i);
      for (int s : succ[i])
        if (--indeg[s] == 0) ready.insert(s);
    }
    if (static_cast<int>(g->topo_order.size()) == n) return;
    // Find one cycle among the rest and name it.
    std::vector<int> state(n, 0), stack;
    std::vector<int> cycle;
    std::function<bool(int)> dfs = [&](int u) {
      state[u] = 1;
      stack.push_back(u);
      for (int v : succ[u]) {
        if (indeg[v] == 0) continue;
        if (state[v] == 1) {
          auto it = std::find(stack.begin(), stack.end(), v);
          cycle.assign(it, stack.end());
          return true;
        }
        if (state[v] == 0 && dfs(v)) return true;
      }
      stack.pop_back();
      state[u] = 2;
      return false;
    };
    for (int i = 0; i < n && cycle.empty(); ++i)
      if (indeg[i] > 0 && state[i] == 0) dfs(i);
    std::string path;
    for (int i : cycle) path += g->operators[i].name + " -> ";
    path += g->operators[cycle.front()].name;
    // Report at the input that closes the cycle (the first operator's input from the last one).
    const OperatorSpec& first = g->operators[cycle.front()];
    const OperatorSpec& last = g->operators[cycle.back()];
    Loc where = first.loc;
    for (const auto& in : first.inputs)
      for (const auto& out : last.outputs)
        if (in.topic == out.topic) where = in.loc;
    Error(where, fmt::format("cycle {}: declare one input of the loop `back_edge: true` if it is "
                             "intended",
                             path));
  }

 private:
  const Registry& reg_;
  std::set<std::string> external_;  // the topics of `external:`
  std::vector<ProfileError>* errors_;
  size_t suppressed_ = 0;
};

}  // namespace

bool LoadProfile(const std::string& path, const Registry& registry, GraphSpec* out,
                 std::vector<ProfileError>* errors) {
  Loader loader(registry, errors);
  RawProfile raw;
  if (!loader.ReadFile(path, 0, &raw)) return false;
  loader.Build(raw, out);
  return errors->empty();
}

}  // namespace deixis::graph
