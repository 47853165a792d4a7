// A name-keyed registry of factories: adding a member is one registration line in its own file.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace rct {

template <class Base>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>()>;
  struct Entry {
    std::string name, description;
    Factory make;
  };

  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  /// Registers a factory; returns true so it can initialise a static. Throws on a duplicate.
  bool add(const std::string& name, const std::string& description, Factory make) {
    if (!entries_.emplace(name, Entry{name, description, std::move(make)}).second)
      throw std::logic_error(kind_ + " '" + name + "' is registered twice");
    return true;
  }

  bool contains(const std::string& name) const { return entries_.count(name) != 0; }

  /// Throws std::invalid_argument listing the valid names when `name` is unknown.
  const Entry& at(const std::string& name) const {
    const auto it = entries_.find(name);
    if (it == entries_.end())
      throw std::invalid_argument("unknown " + kind_ + " '" + name + "'; valid: " + names_joined());
    return it->second;
  }

  std::unique_ptr<Base> make(const std::string& name) const { return at(name).make(); }

  std::vector<const Entry*> entries() const {
    std::vector<const Entry*> v;
    for (const auto& [name, e] : entries_) v.push_back(&e);
    return v;
  }

  std::string names_joined() const {
    std::string s;
    for (const auto& [name, e] : entries_) {
      if (!s.empty()) s += ", ";
      s += name;
    }
    return s;
  }

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

}  // namespace rct
