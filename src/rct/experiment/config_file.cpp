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

std::string scalar_text(const toml::node& n, const std::string& key, const std::string& at) {
  if (auto s = toml_scalar_text(n)) return *s;
  throw ConfigError(at + ": " + key + ": expected a number, boolean or string");
}

void flatten(const toml::table& t, const std::string& prefix, const std::string& origin,
             std::vector<Assignment>& out) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    // A node read from another file (an experiment's `extends`) names that file.
    const std::string at = document_site(origin).at(node, "").line;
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
  // A per-joint list equal on every joint, given before or after the robot, is that number on
  // every joint of the robot (a file applies its tables in key order).
  fit_to_arm(cfg);
}

namespace {

// [tuner.bounds] "pid.ki" = [lo, hi]: the log10 interval of a non-network scheme's gain.
void read_bounds(TunerParams& p, const toml::node& node, const TomlSite& site) {
  const std::string takes = "expected a table of key = [lo, hi]";
  if (!node.is_table()) site.fail(takes);
  for (const auto& [k, v] : *node.as_table()) {
    const TomlSite here = site.at(v, k.str());
    const toml::array* a = v.as_array();
    if (!a || a->size() != 2 || !(*a)[0].value<double>() || !(*a)[1].value<double>())
      here.fail("expected [log10 lower, log10 upper]");
    const bool known = std::any_of(parameter_specs().begin(), parameter_specs().end(),
                                   [&](const ParameterSpec& s) { return s.key == k.str(); });
    if (!known) here.fail("not a parameter key (`rct params`)");
    p.bounds[std::string(k.str())] = {*(*a)[0].value<double>(), *(*a)[1].value<double>()};
  }
}

// A setting's file value as its text: a name from a string, a number as written back, a whole
// number in digits (the shortest form of 1000000 is "1e+06", which no count reads).
void read_setting(const TunerSetting& s, TunerParams& p, const toml::node& node,
                  const TomlSite& site) {
  std::string text;
  if (s.kind == TunerSetting::Kind::kName) {
    const auto v = node.value<std::string>();
    if (!v) site.fail(s.expected);
    text = *v;
  } else {
    const auto num = node.value<double>();
    if (!num) site.fail("expected a number");
    const bool whole =
        s.kind == TunerSetting::Kind::kCount && *num == std::floor(*num) && std::abs(*num) <= 1e15;
    text = whole ? std::to_string(static_cast<long long>(*num)) : format_double(*num);
  }
  try {
    set_tuner_setting(p, s.row.key, text);
  } catch (const std::invalid_argument& e) {
    site.fail(e.what());
  }
}

TomlFormat<TunerParams> declare_tuner_format() {
  TomlFormat<TunerParams> f{"[tuner]", {}};
  for (const TunerSetting& s : tuner_settings())
    f.fields.push_back({s.row.key,
                        // The refusal's words, as the docs' "takes".
                        s.expected.substr(s.expected.rfind("expected ", 0) == 0 ? 9 : 0),
                        s.row.description,
                        [&s](TunerParams& p, const toml::node& n, const TomlSite& site) {
                          read_setting(s, p, n, site);
                        }});
  f.fields.push_back({"bounds", "a table of \"key\" = [log10 lo, log10 hi]",
                      "the log10 interval of a non-network scheme's tuned gain, by its key",
                      read_bounds});
  return f;
}

}  // namespace

const TomlFormat<TunerParams>& tuner_format() {
  static const TomlFormat<TunerParams> format = declare_tuner_format();
  return format;
}

TunerParams tuner_from_toml(const toml::node& t, const TomlSite& site, TunerParams p) {
  tuner_format().read(table_value(t, site), p, site);
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(site.line + ": " + e.what());
  }
  return p;
}

TunerParams tuner_from_toml(const toml::node& t, const std::string& name, TunerParams start) {
  return tuner_from_toml(t, document_site(name).at(t, "tuner"), std::move(start));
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
