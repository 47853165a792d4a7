// Parameter blocks: the structs that a part of the program declares with its own rows (a scheme's
// gains), held by the run's configuration without the configuration naming them. A scheme file
// defines its struct, its rows and one RCT_REGISTER_PARAMETERS line; its keys then exist in
// experiment files, --set, result columns and sweeps, in the block's declared place.
#pragma once

#include <any>
#include <cstddef>
#include <string>
#include <typeindex>
#include <vector>

#include "rct/params/parameter_row.hpp"

namespace rct {

/// One declared block: its name (the keys' prefix, "pid"), its place among the blocks in the
/// parameter table (result columns follow it, so a new block picks an unused number and every
/// column before it stays put), the schemes it applies to, its defaults and its rows.
struct BlockDeclaration {
  std::string name;
  int order = 0;
  std::type_index type = typeid(void);
  std::any defaults;
  std::vector<ParameterRow<std::any>> rows;
};

/// Every declared block, in order. Declaring after the first use of the list is an error
/// (std::logic_error): blocks are declared by static registration, before main.
const std::vector<BlockDeclaration>& parameter_blocks();

/// Adds a block; returns true so it can initialise a static. Throws std::logic_error for a
/// duplicate name, type or order, or a row whose key does not start with "name.".
bool declare_parameter_block(BlockDeclaration b);

/// One value of every declared block (defaults at construction): a plain, copyable value.
class ParameterBlocks {
 public:
  ParameterBlocks();
  template <class T>
  T& get() {
    return std::any_cast<T&>(values_[index_of(typeid(T))]);
  }
  template <class T>
  const T& get() const {
    return std::any_cast<const T&>(values_[index_of(typeid(T))]);
  }
  std::any& at(std::size_t i) { return values_[i]; }
  const std::any& at(std::size_t i) const { return values_[i]; }

 private:
  static std::size_t index_of(std::type_index t);  ///< throws std::logic_error if undeclared
  std::vector<std::any> values_;
};

/// The rows of T as rows of the type-erased block that holds a T.
template <class T>
std::vector<ParameterRow<std::any>> erase_rows(const std::vector<ParameterRow<T>>& rows) {
  std::vector<ParameterRow<std::any>> out;
  for (const ParameterRow<T>& r : rows)
    out.push_back(lift<std::any>(
        r, [](auto& a) -> auto& {
          using A = std::remove_reference_t<decltype(a)>;
          if constexpr (std::is_const_v<A>)
            return std::any_cast<const T&>(a);
          else
            return std::any_cast<T&>(a);
        }));
  return out;
}

template <class T>
BlockDeclaration block_declaration(std::string name, int order, std::vector<ParameterRow<T>> rows,
                                   const std::vector<std::string>& schemes) {
  for (ParameterRow<T>& r : rows)
    if (r.scope.kind == Scope::kEveryRun) r.scope = Scope{Scope::kSchemes, schemes};
  return BlockDeclaration{std::move(name), order, typeid(T), std::any(T{}), erase_rows(rows)};
}

/// Declares block T named `name` (its keys "name.*") at place `order`, its rows from the
/// expression `rows` (a std::vector<ParameterRow<T>>), applying to the schemes listed after it.
#define RCT_REGISTER_PARAMETERS(T, name, order, rows, ...)           \
  [[maybe_unused]] static const bool rct_registered_parameters_##T = \
      ::rct::declare_parameter_block(                                \
          ::rct::block_declaration<T>(name, order, rows, {__VA_ARGS__}))

}  // namespace rct
