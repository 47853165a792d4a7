#include "rct/sweep/sweep_format.hpp"

#include <cmath>

#include "rct/io/number_text.hpp"
#include "rct/sweep/sweep_plan.hpp"

namespace rct {

namespace {

constexpr std::size_t kMaxRuns = kMaxSweepRuns;

std::string value_text(const toml::node& n, const std::string& at) {
  if (auto s = toml_scalar_text(n)) return *s;  // the text experiment files give it too
  if (auto a = n.as_array()) {                  // a three-vector value
    std::string joined;
    for (const toml::node& e : *a) {
      if (!e.is_number()) throw ConfigError(at + ": vector elements must be numbers");
      if (!joined.empty()) joined += ',';
      joined += value_text(e, at);
    }
    if (joined.empty()) throw ConfigError(at + ": empty vector");
    return joined;
  }
  throw ConfigError(at + ": expected a number, boolean, string or vector");
}

// A range axis { from, to, count | step, scale } as its file gives it.
struct Range {
  double from = 0, to = 0;
  std::optional<double> step;
  std::optional<long> count;
  std::string scale = "linear";
};

const TomlFormat<Range>& range_format() {
  const auto number = [](double Range::*field) {
    return [field](Range& r, const toml::node& n, const TomlSite& site) {
      r.*field = number_value(n, site, "a number");
    };
  };
  static const TomlFormat<Range> format{
      "range",
      {{"from", "a number", "the first value", number(&Range::from), true},
       {"to", "a number", "the last value", number(&Range::to), true},
       {"count", "a whole number >= 1", "values from `from` to `to`, evenly on the scale",
        [](Range& r, const toml::node& n, const TomlSite& site) {
          // Any count is read; one longer than a sweep may be is refused by its length.
          r.count = long(whole_value(n, site, 1, 1000000000000LL, "an integer >= 1"));
        }},
       {"step", "a number > 0", "the spacing of a linear range (default 1; not with count)",
        [](Range& r, const toml::node& n, const TomlSite& site) {
          r.step = number_value(n, site, "a number");
        }},
       {"scale", "\"linear\" or \"log\"", "the spacing of `count` values (log: needs count)",
        [](Range& r, const toml::node& n, const TomlSite& site) {
          r.scale = choice_value(n, site, {"linear", "log"}, "\"linear\" or \"log\"");
        }}}};
  return format;
}

std::vector<double> range_values(const toml::table& t, const TomlSite& site) {
  Range r;
  range_format().read(t, r, site);
  const std::string at = site.line + ": " + site.key;
  if (r.count && r.step) throw ConfigError(at + ": give count or step, not both");
  std::vector<double> v;
  if (r.scale == "log") {
    if (!r.count) throw ConfigError(at + ": a log range needs count");
    if (!(r.from > 0 && r.to > 0)) throw ConfigError(at + ": a log range needs from, to > 0");
    for (long i = 0; i < *r.count; ++i)
      v.push_back(*r.count == 1
                      ? r.from
                      : r.from * std::pow(r.to / r.from, double(i) / double(*r.count - 1)));
    if (*r.count > 1) v.back() = r.to;
  } else if (r.count) {
    for (long i = 0; i < *r.count; ++i)
      v.push_back(*r.count == 1 ? r.from
                                : r.from + (r.to - r.from) * double(i) / double(*r.count - 1));
    if (*r.count > 1) v.back() = r.to;
  } else {
    const double s = r.step.value_or(1.0);
    if (!(s > 0) || r.to < r.from)
      throw ConfigError(at + ": a stepped range needs step > 0, to >= from");
    const long n = long(std::floor((r.to - r.from) / s + 1e-9)) + 1;
    if (n > long(kMaxRuns)) throw ConfigError(at + ": range too long");
    for (long i = 0; i < n; ++i) v.push_back(r.from + s * double(i));
  }
  return v;
}

// The values of one axis, as text, at `site` ("axes.key" or "zip.key").
std::vector<std::string> axis_values(const toml::node& n, const TomlSite& site) {
  const std::string at = site.line + ": " + site.key;
  std::vector<std::string> out;
  if (const toml::table* r = n.as_table()) {
    for (double x : range_values(*r, site)) out.push_back(format_double(x));
  } else if (const toml::array* a = n.as_array()) {
    for (const toml::node& e : *a) {
      const TomlSite here = site.at(e, "");
      out.push_back(value_text(e, here.line + ": " + here.key));
    }
  } else {
    out.push_back(value_text(n, at));  // a single value: an axis of one
  }
  if (out.empty()) throw ConfigError(at + ": empty axis");
  return out;
}

Axis read_axis(const std::string& key, const toml::node& n, const TomlSite& site) {
  return {key, site.key, site.line + ": " + site.key, axis_values(n, site)};
}

void read_base(SweepPart& p, const toml::node& n, const TomlSite& site) {
  p.base = table_assignments(table_value(n, site), "", site.origin);
}

void read_tuner(SweepPart& p, const toml::node& n, const TomlSite& site) {
  p.tuner = &n;
  p.tuner_site = site;
}

void read_axes(SweepPart& p, const toml::node& n, const TomlSite& site) {
  p.axes.emplace();
  for (const auto& [k, v] : table_value(n, site))
    p.axes->push_back(read_axis(std::string(k.str()), v, site.at(v, k.str())));
}

void read_zip(SweepPart& p, const toml::node& n, const TomlSite& site) {
  if (!n.is_array_of_tables()) site.fail("expected [[zip]] tables");
  p.zip.emplace();
  for (const toml::node& g : *n.as_array()) {
    const TomlSite group_site = site.at(g, "");
    std::vector<Axis> group;
    for (const auto& [k, v] : *g.as_table())
      group.push_back(read_axis(std::string(k.str()), v, group_site.at(v, k.str())));
    if (group.empty()) group_site.fail("empty zip group");
    p.zip->push_back(std::move(group));
  }
}

using PartReader = void (*)(SweepPart&, const toml::node&, const TomlSite&);

// A key of SweepPart, read into the part of T that `part` gives (the top's, or [quick]'s).
template <class T>
TomlField<T> part_field(const char* key, const char* takes, const char* meaning, PartReader read,
                        SweepPart& (*part)(T&)) {
  return {key, takes, meaning, [read, part](T& t, const toml::node& n, const TomlSite& site) {
            read(part(t), n, site);
          }};
}

SweepPart& main_part(SweepFile& f) { return f.main; }
SweepPart& same_part(SweepPart& p) { return p; }

// The words of [base], [tuner], [axes] and [[zip]] at the top, and in [quick].
struct PartWords {
  const char *base, *tuner, *axes, *zip;
};

template <class T>
std::vector<TomlField<T>> part_fields(SweepPart& (*part)(T&), const PartWords& w) {
  return {
      part_field<T>("base", "a table of parameter keys (`rct params`)", w.base, read_base, part),
      part_field<T>("tuner", "a table ([tuner])", w.tuner, read_tuner, part),
      part_field<T>("axes", "a table of key = values", w.axes, read_axes, part),
      part_field<T>("zip", "[[zip]] tables of key = values", w.zip, read_zip, part)};
}

const TomlFormat<SweepPart>& quick_format() {
  static const TomlFormat<SweepPart> format{
      "[quick]",
      part_fields<SweepPart>(same_part,
                             {"parameters applied after [base]'s", "settings read over [tuner]'s",
                              "axes in place of their namesakes in [axes] (each must have one)",
                              "[[quick.zip]] groups in place of every [[zip]] group"})};
  return format;
}

const TomlFormat<SweepFile>& about_format() {
  static const TomlFormat<SweepFile> format{
      "[sweep]",
      {{"description", "a string", "what the sweep is for (the study report's heading text)",
        [](SweepFile& f, const toml::node& n, const TomlSite& site) {
          f.description = string_value(n, site, "a string");
        }}}};
  return format;
}

TomlFormat<SweepFile> declare_sweep_format() {
  TomlFormat<SweepFile> f{"sweep file", {}};
  f.fields.push_back({"sweep", "a table ([sweep])", "the sweep's description",
                      [](SweepFile& s, const toml::node& n, const TomlSite& site) {
                        about_format().read(table_value(n, site), s, site);
                      }});
  for (TomlField<SweepFile>& p : part_fields<SweepFile>(
           main_part, {"every run's parameters (\"learning.eta\" = \"tuned\" tunes the run's gain)",
                       "the search of a tuned run's gain",
                       "each key's values (a list, one value, or a range table); the runs are the "
                       "Cartesian product of the axes and zip groups",
                       "keys whose values vary together (equal lengths): one axis per group"}))
    f.fields.push_back(p);
  f.fields.push_back({"quick", "a table ([quick])", "a short variant of the sweep (--quick)",
                      [](SweepFile& s, const toml::node& n, const TomlSite& site) {
                        s.quick.emplace();
                        quick_format().read(table_value(n, site), *s.quick, site);
                      }});
  return f;
}

}  // namespace

const TomlFormat<SweepFile>& sweep_format() {
  static const TomlFormat<SweepFile> format = declare_sweep_format();
  return format;
}

std::string sweep_file_description(const std::string& text, const std::string& name) {
  // Lenient: a sweep file an older rct wrote may not read as a whole; its [sweep] table still does.
  try {
    const toml::table doc = parse_toml(text, name);
    SweepFile f;
    if (const toml::node* about = doc.get("sweep"))
      about_format().read(table_value(*about, document_site(name).at(*about, "sweep")), f,
                          document_site(name).at(*about, "sweep"));
    return f.description;
  } catch (const ConfigError&) {
    return "";
  }
}

std::vector<TomlFormatDoc> sweep_file_docs() {
  std::vector<TomlFormatDoc> docs = {
      {"sweep file",
       "`rct sweep FILE`: a base run and the keys swept over it; every run is identified by "
       "a hash of its resolved parameters. [quick] is checked whether or not --quick is given.",
       sweep_format().docs()},
      {"[sweep]", "About the sweep.", about_format().docs()},
      {"[quick] (sweep)", "A short variant of the same sweep, for CI (`--quick`).",
       quick_format().docs()},
      {"range", "An axis given as a range: { from, to, count } or { from, to, step }.",
       range_format().docs()}};
  docs.push_back({"[tuner]", "The search of each tuned run's gain (as an experiment's [tuner]).",
                  tuner_format().docs()});
  return docs;
}

}  // namespace rct
