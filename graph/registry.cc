#include "graph/registry.h"

#include <cstdio>
#include <cstdlib>

namespace deixis::graph {

Registry& Registry::Global() {
  static Registry* r = new Registry();  // never destroyed: registration runs in static init
  return *r;
}

bool Registry::Add(Contract contract, OperatorFactory factory) {
  std::string type = contract.type;
  if (entries_.count(type) != 0) {
    std::fprintf(stderr, "deixis: operator type '%s' registered twice\n", type.c_str());
    std::abort();
  }
  entries_.emplace(type, Entry{std::move(contract), std::move(factory)});
  return true;
}

const Contract* Registry::Find(const std::string& type) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second.contract;
}

std::unique_ptr<Operator> Registry::Create(const std::string& type, const Params& params) const {
  auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : it->second.factory(params);
}

std::vector<const Contract*> Registry::All() const {
  std::vector<const Contract*> out;
  for (const auto& [name, e] : entries_) out.push_back(&e.contract);
  return out;
}

}  // namespace deixis::graph
