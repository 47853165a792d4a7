#include "rct/experiment/config_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rct/experiment/tuner_settings.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

std::optional<std::string> toml_scalar_text(const toml::node& n) {
  if (auto v = n.as_floating_point()) return format_double(v->get());
  if (auto v = n.as_integer()) return std::to_string(v->get());
  if (auto v = n.as_boolean()) return std::string(v->get() ? "true" : "false");
  if (auto v = n.as_string()) return v->get();
  return std::nullopt;
}

namespace {

// A node read from another file (an experiment's `extends`) names that file.
std::string where(const std::string& origin, const toml::source_region& r) {
  return (r.path && !r.path->empty() ? *r.path : origin) + ":" + std::to_string(r.begin.line);
}

std::string scalar_text(const toml::node& n, const std::string& key, const std::string& at) {
  if (auto s = toml_scalar_text(n)) return *s;
  throw ConfigError(at + ": " + key + ": expected a number, boolean or string");
}

void flatten(const toml::table& t, const std::string& prefix, const std::string& origin,
             std::vector<Assignment>& out) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const std::string at = where(origin, node.source());
    if (const toml::table* sub = node.as_table()) {
      flatten(*sub, key, origin, out);
    } else if (const toml::array* arr = node.as_array()) {
      std::string joined;
      for (const toml::node& e : *arr) {
        if (!e.is_number()) throw ConfigError(at + ": " + key + ": array elements must be numbers");
        if (!joined.empty()) joined += ',';
        joined += scalar_text(e, key, at);
      }
      if (joined.empty()) throw ConfigError(at + ": " + key + ": empty array");
      out.push_back({key, joined, at});
    } else {
      out.push_back({key, scalar_text(node, key, at), at});
    }
  }
}

}  // namespace

toml::table parse_toml(const std::string& text, const std::string& origin_name) {
  try {
    return toml::parse(text, origin_name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(origin_name + ":" + std::to_string(e.source().begin.line) + ": " +
                      std::string(e.description()));
  }
}

std::vector<Assignment> parse_toml_assignments(const std::string& text,
                                               const std::string& origin_name) {
  const toml::table t = parse_toml(text, origin_name);
  std::vector<Assignment> out;
  flatten(t, "", origin_name, out);
  return out;
}

std::vector<Assignment> table_assignments(const toml::table& t, const std::string& prefix,
                                          const std::string& origin_name) {
  std::vector<Assignment> out;
  flatten(t, prefix, origin_name, out);
  return out;
}

std::vector<Assignment> read_toml_assignments(const std::filesystem::path& file) {
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read config file " + file.string());
  return parse_toml_assignments(*text, file.string());
}

void apply_assignments(RunConfig& cfg, const std::vector<Assignment>& assignments) {
  const auto apply = [&cfg](const Assignment& a) {
    try {
      set_parameter(cfg, a.key, a.value);
    } catch (const ConfigError& e) {
      throw ConfigError(a.origin + ": " + e.what());
    }
  };
  for (const Assignment& a : assignments)
    if (a.key == "gains.set") apply(a);
  for (const Assignment& a : assignments)
    if (a.key != "gains.set") apply(a);
}

std::string line_of(const std::string& origin_name, const toml::node& n) {
  return where(origin_name, n.source());
}

TunerParams tuner_from_toml(const toml::node& t, const std::string& name, TunerParams p) {
  if (!t.is_table()) throw ConfigError(line_of(name, t) + ": tuner: expected a table");
  for (const auto& [k, node] : *t.as_table()) {
    const std::string key(k.str());
    const std::string at = line_of(name, node) + ": tuner." + key;
    if (key == "bounds") {
      // [tuner.bounds] "pid.ki" = [lo, hi]: the log10 interval of a non-network scheme's gain.
      if (!node.is_table()) throw ConfigError(at + ": expected a table of key = [lo, hi]");
      for (const auto& [gk, gv] : *node.as_table()) {
        const std::string bound_key(gk.str());  // a name of its own: lambdas take no binding
        const std::string here = line_of(name, gv) + ": tuner.bounds." + bound_key;
        const toml::array* a = gv.as_array();
        if (!a || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>())
          throw ConfigError(here + ": expected [log10 lower, log10 upper]");
        const bool known = std::any_of(parameter_specs().begin(), parameter_specs().end(),
                                       [&](const ParameterSpec& s) { return s.key == bound_key; });
        if (!known) throw ConfigError(here + ": not a parameter key (`rct params`)");
        p.bounds[bound_key] = {*(*a)[0].value<double>(), *(*a)[1].value<double>()};
      }
      continue;
    }
    const TunerSetting* s = find_tuner_setting(key);
    if (!s) throw ConfigError(line_of(name, node) + ": unknown key 'tuner." + key + "'");
    // The file's value as the setting's text: a name from a string, a number as written back, a
    // whole number in digits (the shortest form of 1000000 is "1e+06", which no count reads).
    std::optional<std::string> text;
    if (s->kind == TunerSetting::Kind::kName) {
      text = node.value<std::string>();
      if (!text) throw ConfigError(at + ": " + s->expected);
    } else {
      const auto num = node.value<double>();
      if (!num) throw ConfigError(at + ": expected a number");
      const bool whole = s->kind == TunerSetting::Kind::kCount && *num == std::floor(*num) &&
                         std::abs(*num) <= 1e15;
      text = whole ? std::to_string(static_cast<long long>(*num)) : format_double(*num);
    }
    try {
      set_tuner_setting(p, key, *text);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(at + ": " + e.what());
    }
  }
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(line_of(name, t) + ": " + e.what());
  }
  return p;
}

Assignment parse_set_option(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + text + "': expected key=value");
  return {text.substr(0, eq), text.substr(eq + 1), "--set"};
}

std::string toml_value(const std::string& text) {
  const TypedText t = typed_text(text);
  // Integers stay integers (TOML tells them apart); other numbers in their shortest exact form.
  switch (t.kind) {
    case TypedText::kBool:
    case TypedText::kWhole:
      return text;
    case TypedText::kNumber:
      return format_double(t.numbers[0]);
    case TypedText::kNumbers: {
      std::string s = "[";
      for (std::size_t i = 0; i < t.numbers.size(); ++i)
        s += (i ? ", " : "") + format_double(t.numbers[i]);
      return s + "]";
    }
    case TypedText::kText:
      break;
  }
  // A basic string: quotes and backslashes escaped, and control characters too (TOML forbids them
  // bare; a title may hold one, written in its file as an escape: found by fuzzing).
  std::string s = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", u);
      s += esc;
    } else {
      s += c;
    }
  }
  return s + "\"";
}

std::string toml_quoted_key(const std::string& key) { return toml_value(key); }

}  // namespace rct
