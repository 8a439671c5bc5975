// The operator registry. Operators register themselves with their contract:
//
//   class SkeletonFeatures : public graph::Operator {
//    public:
//     static graph::Contract GetContract();
//     explicit SkeletonFeatures(const graph::Params& p);
//     ...
//   };
//   DEIXIS_REGISTER_OPERATOR(SkeletonFeatures);
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "graph/operator.h"

namespace deixis::graph {

using OperatorFactory = std::function<std::unique_ptr<Operator>(const Params&)>;

class Registry {
 public:
  // The process-wide registry that DEIXIS_REGISTER_OPERATOR fills.
  static Registry& Global();

  // Returns true; aborts at start-up on a duplicate type name (a programming error).
  bool Add(Contract contract, OperatorFactory factory);
  const Contract* Find(const std::string& type) const;
  std::unique_ptr<Operator> Create(const std::string& type, const Params& params) const;
  std::vector<const Contract*> All() const;  // sorted by type name

 private:
  struct Entry {
    Contract contract;
    OperatorFactory factory;
  };
  std::map<std::string, Entry> entries_;
};

template <typename T>
concept RegistrableOperator = std::is_base_of_v<Operator, T> && requires(const Params& p) {
  { T::GetContract() } -> std::same_as<Contract>;
  T(p);
};

}  // namespace deixis::graph

#define DEIXIS_REGISTER_OPERATOR(Class)                                                        \
  static_assert(::deixis::graph::RegistrableOperator<Class>, #Class                            \
                " must derive from graph::Operator, have a static Contract GetContract()"      \
                " and a constructor from const graph::Params&");                               \
  [[maybe_unused]] static const bool deixis_registered_##Class =                               \
      ::deixis::graph::Registry::Global().Add(                                                 \
          Class::GetContract(),                                                                \
          [](const ::deixis::graph::Params& p) -> std::unique_ptr<::deixis::graph::Operator> { \
            return std::make_unique<Class>(p);                                                 \
          })
