#include "rct/params/toml_format.hpp"

#include <algorithm>
#include <cmath>

namespace rct {

namespace {

std::string joined(const std::vector<std::string>& keys, const char* last) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i)
    s += (i == 0 ? "" : i + 1 == keys.size() ? last : ", ") + keys[i];
  return s;
}

// A Markdown table cell: a bar would end it.
std::string cell(const std::string& text) {
  std::string s;
  for (const char c : text) s += c == '|' ? std::string("\\|") : std::string(1, c);
  return s;
}

}  // namespace

TomlSite document_site(const std::string& origin) { return {origin, origin, ""}; }

toml::table parse_toml(const std::string& text, const std::string& origin_name) {
  try {
    return toml::parse(text, origin_name);
  } catch (const toml::parse_error& e) {
    throw ConfigError(origin_name + ":" + std::to_string(e.source().begin.line) + ": " +
                      std::string(e.description()));
  }
}

TomlSite TomlSite::at(const toml::node& node, std::string_view child) const {
  const toml::source_region& r = node.source();
  const std::string file = r.path && !r.path->empty() ? *r.path : origin;
  std::string path = key;
  if (!child.empty()) path += (path.empty() ? "" : ".") + std::string(child);
  return {origin, file + ":" + std::to_string(r.begin.line), path};
}

void TomlSite::fail(const std::string& why) const {
  throw ConfigError(line + ": " + (key.empty() ? "" : key + ": ") + why);
}

void fail_unknown_key(const TomlSite& site, const std::vector<std::string>& keys) {
  throw ConfigError(site.line + ": unknown key '" + site.key + "' (" + joined(keys, ", ") + ")");
}

void fail_missing_keys(const TomlSite& site, const std::vector<std::string>& keys) {
  site.fail("needs " + joined(keys, " and "));
}

const toml::table& table_value(const toml::node& n, const TomlSite& site) {
  if (const toml::table* t = n.as_table()) return *t;
  site.fail("expected a table");
}

std::string string_value(const toml::node& n, const TomlSite& site, const std::string& takes) {
  if (const auto s = n.value_exact<std::string>()) return *s;
  site.fail("expected " + takes);
}

double number_value(const toml::node& n, const TomlSite& site, const std::string& takes) {
  const auto v = n.is_number() ? n.value<double>() : std::nullopt;
  if (!v || !std::isfinite(*v)) site.fail("expected " + takes);
  return *v;
}

long long whole_value(const toml::node& n, const TomlSite& site, long long lo, long long hi,
                      const std::string& takes) {
  const auto v = n.is_number() ? n.value<double>() : std::nullopt;
  if (!v || *v != std::floor(*v) || *v < double(lo) || *v > double(hi))
    site.fail("expected " + takes);
  return static_cast<long long>(*v);
}

bool bool_value(const toml::node& n, const TomlSite& site, const std::string& takes) {
  if (const auto b = n.value_exact<bool>()) return *b;
  site.fail("expected " + takes);
}

std::vector<double> numbers_value(const toml::node& n, const TomlSite& site, std::size_t count,
                                  const std::string& takes) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != count) site.fail("expected " + takes);
  std::vector<double> out;
  for (const toml::node& e : *a) {
    const auto v = e.is_number() ? e.value<double>() : std::nullopt;
    if (!v || !std::isfinite(*v)) site.fail("expected " + takes);
    out.push_back(*v);
  }
  return out;
}

std::string choice_value(const toml::node& n, const TomlSite& site,
                         std::initializer_list<const char*> choices, const std::string& takes) {
  const auto s = n.value_exact<std::string>();
  if (s && std::any_of(choices.begin(), choices.end(), [&](const char* c) { return *s == c; }))
    return *s;
  site.fail("expected " + takes);
}

std::vector<std::string> strings_value(const toml::node& n, const TomlSite& site,
                                       const std::vector<std::string>& choices, bool non_empty,
                                       const std::string& takes) {
  const toml::array* a = n.as_array();
  if (!a || (non_empty && a->empty())) site.fail("expected " + takes);
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    const auto s = e.value_exact<std::string>();
    if (!s || (!choices.empty() && std::find(choices.begin(), choices.end(), *s) == choices.end()))
      site.fail("expected " + takes);
    out.push_back(*s);
  }
  return out;
}

std::string formats_markdown(const std::string& title, const std::vector<TomlFormatDoc>& tables) {
  std::string s = "# " + title + "\n";
  for (const TomlFormatDoc& t : tables) {
    s += "\n## " + t.table + "\n\n" + t.about + "\n\n| key | takes | meaning |\n|---|---|---|\n";
    for (const TomlFieldDoc& f : t.fields)
      s += "| `" + cell(f.key) + "`" + (f.required ? " (required)" : "") + " | " + cell(f.takes) +
           " | " + cell(f.meaning) + " |\n";
  }
  return s;
}

}  // namespace rct
