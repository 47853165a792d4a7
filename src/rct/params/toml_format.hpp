// A file format declared once: the keys of one TOML table, what each takes and means, and how
// it is read into a struct. The readers of experiment, sweep and calibration files, the [tuner]
// table and `rct formats` (the docs) all go through a declaration like this, so a key is read,
// refused and documented from the one place it is declared (in the spirit of Drake's
// Serialize(Archive*)). What one key means for another (a target that names a row of the
// experiment) is resolved after reading, by the format's own code.
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rct/params/parameter_row.hpp"

namespace rct {

/// Where a value sits, for refusals: "file:line" and its dotted key from the document's top.
struct TomlSite {
  std::string origin;  ///< the file read (a node from an extended file names its own)
  std::string line;    ///< "file:line" of the node
  std::string key;     ///< "config.eta"; empty for the document itself

  /// The site of `node` under this one at `child` (a key, or "" for an array element).
  TomlSite at(const toml::node& node, std::string_view child) const;
  /// "file:line: key: why" as a ConfigError.
  [[noreturn]] void fail(const std::string& why) const;
};

/// The site of a document read from `origin` (its line: the file's name alone).
TomlSite document_site(const std::string& origin);

/// Parses TOML text; a syntax error becomes a ConfigError "origin:line: description".
toml::table parse_toml(const std::string& text, const std::string& origin_name);

/// "file:line: unknown key 'k' (a, b, c)".
[[noreturn]] void fail_unknown_key(const TomlSite& site, const std::vector<std::string>& keys);
/// "file:line: key: needs a, b and c".
[[noreturn]] void fail_missing_keys(const TomlSite& site, const std::vector<std::string>& keys);

/// One key of a table: what it takes (as refusals and the docs word it), what it means, how its
/// node is read into T (calling site.fail to refuse it) and, for a format that is written back,
/// how T writes it (whole lines, "" where the key is left out).
template <class T>
struct TomlField {
  std::string key;
  std::string takes;    ///< "a whole number in 1..1000"
  std::string meaning;  ///< one line for the docs
  std::function<void(T&, const toml::node&, const TomlSite&)> read;
  bool required = false;
  std::string (*write)(const T&) = nullptr;  // a pointer: gcc 12 fails on a std::function here
  /// What a missing required key is refused with ("expected [[config]] entries"); none: the
  /// table's required keys are listed ("config: needs table, gains and scheme").
  const char* missing = nullptr;
};

/// A key and its words as the docs list them (the fields of every format, whatever its T).
struct TomlFieldDoc {
  std::string key, takes, meaning;
  bool required = false;
};

/// The declared keys of one table of T.
template <class T>
struct TomlFormat {
  std::string table;  ///< as the docs name it: "experiment file", "[[config]]"
  std::vector<TomlField<T>> fields;

  const TomlField<T>* find(std::string_view key) const {
    for (const TomlField<T>& f : fields)
      if (f.key == key) return &f;
    return nullptr;
  }
  /// Reads every key of `t` (at `site`) into `out`. An unknown key is refused naming the valid
  /// ones, a missing required key naming every required one.
  void read(const toml::table& t, T& out, const TomlSite& site) const {
    for (const auto& [k, node] : t) {
      const TomlField<T>* f = find(k.str());
      if (!f) fail_unknown_key(site.at(node, k.str()), keys());
      f->read(out, node, site.at(node, k.str()));
    }
    std::vector<std::string> required;
    bool missing = false;
    for (const TomlField<T>& f : fields)
      if (f.required) {
        if (f.missing && !t.contains(f.key)) throw ConfigError(site.line + ": " + f.missing);
        required.push_back(f.key);
        missing = missing || !t.contains(f.key);
      }
    if (missing) fail_missing_keys(site, required);
  }
  /// The keys' lines in their declared order (the fields that write).
  std::string write(const T& value) const {
    std::string s;
    for (const TomlField<T>& f : fields)
      if (f.write) s += f.write(value);
    return s;
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const TomlField<T>& f : fields) out.push_back(f.key);
    return out;
  }
  std::vector<TomlFieldDoc> docs() const {
    std::vector<TomlFieldDoc> out;
    for (const TomlField<T>& f : fields) out.push_back({f.key, f.takes, f.meaning, f.required});
    return out;
  }
};

// Values of a node, each refused with the field's own words (`takes`) when the node is not one.

/// The node as a table (refused "expected a table" otherwise).
const toml::table& table_value(const toml::node& n, const TomlSite& site);
std::string string_value(const toml::node& n, const TomlSite& site, const std::string& takes);
/// A finite number.
double number_value(const toml::node& n, const TomlSite& site, const std::string& takes);
/// A whole number in [lo, hi], written as an integer or as a number with no fraction.
long long whole_value(const toml::node& n, const TomlSite& site, long long lo, long long hi,
                      const std::string& takes);
bool bool_value(const toml::node& n, const TomlSite& site, const std::string& takes);
/// A list of exactly `count` finite numbers.
std::vector<double> numbers_value(const toml::node& n, const TomlSite& site, std::size_t count,
                                  const std::string& takes);
/// One of `choices`, as a string.
std::string choice_value(const toml::node& n, const TomlSite& site,
                         std::initializer_list<const char*> choices, const std::string& takes);
/// A list of strings, each one of `choices` when any are given; refused when empty and
/// `non_empty`.
std::vector<std::string> strings_value(const toml::node& n, const TomlSite& site,
                                       const std::vector<std::string>& choices, bool non_empty,
                                       const std::string& takes);

/// A table of the documented formats, as `rct formats` prints them: one section per table.
struct TomlFormatDoc {
  std::string table;  ///< "[[config]]"
  std::string about;  ///< a sentence on the table
  std::vector<TomlFieldDoc> fields;
};

/// The formats' docs as Markdown: one section per table, a row per key.
std::string formats_markdown(const std::string& title, const std::vector<TomlFormatDoc>& tables);

}  // namespace rct
