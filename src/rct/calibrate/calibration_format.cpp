#include "rct/calibrate/calibration_format.hpp"

#include <set>

#include "rct/tune/gain_tuner.hpp"

namespace rct {

namespace {

using SearchField = TomlField<SearchPart>;

SearchField algorithm_field(const char* key, std::string CalibrationSearch::*field,
                            std::string SearchPart::*at, const char* meaning) {
  return {key, "an NLopt algorithm name", meaning,
          [field, at](SearchPart& p, const toml::node& n, const TomlSite& site) {
            p.search.*field = string_value(n, site, "an NLopt algorithm name");
            p.*at = site.line;
          }};
}

SearchField count_field(const char* key, int CalibrationSearch::*field, int least,
                        const char* meaning) {
  return {key, "a count >= " + std::to_string(least) + " (at most 1000000)", meaning,
          [field, least](SearchPart& p, const toml::node& n, const TomlSite& site) {
            const int v = int(whole_value(n, site, 0, 1000000, "a count >= 0"));
            if (v < least) site.fail("expected at least " + std::to_string(least));
            p.search.*field = v;
          }};
}

SearchField fraction_field(const char* key, double CalibrationSearch::*field, const char* meaning) {
  return {key, "a fraction in (0, 1)", meaning,
          [field](SearchPart& p, const toml::node& n, const TomlSite& site) {
            const double v = number_value(n, site, "a number");
            if (!(v > 0 && v < 1)) site.fail("expected a fraction of the range in (0, 1)");
            p.search.*field = v;
          }};
}

SearchField positive_field(const char* key, double CalibrationSearch::*field, const char* meaning) {
  return {key, "a number > 0", meaning,
          [field](SearchPart& p, const toml::node& n, const TomlSite& site) {
            const double v = number_value(n, site, "a number");
            if (v <= 0) site.fail("must be positive");
            p.search.*field = v;
          }};
}

// A count of seeds, 1 to 1000.
int seeds_value(const toml::node& n, const TomlSite& site) {
  return int(whole_value(n, site, 1, 1000, "a whole number of network seeds from 1 to 1000"));
}

std::vector<SearchField> search_fields() {
  using S = CalibrationSearch;
  return {algorithm_field("global_algorithm", &S::global_algorithm, &SearchPart::global_at,
                          "the global pass (NLopt GN_*)"),
          count_field("global_evals", &S::global_evals, 0, "evaluations of the global pass"),
          algorithm_field("local_algorithm", &S::local_algorithm, &SearchPart::local_at,
                          "the local refinement (NLopt LN_*, or \"levenberg_marquardt\")"),
          count_field("local_evals", &S::local_evals, 0, "cap of evaluations per local start"),
          count_field("local_starts", &S::local_starts, 1,
                      "local refinements per combination, from the global pass's best"),
          fraction_field("start_separation", &S::start_separation,
                         "two starts differ by at least this fraction of some range"),
          positive_field("ftol", &S::ftol, "a local restart improving less than this stops"),
          fraction_field("xtol", &S::xtol, "a local run stops when every step is below this"),
          count_field("profile_points", &S::profile_points, 2, "profile points per parameter"),
          count_field("profile_evals", &S::profile_evals, 1, "cap of each profile point's search"),
          count_field("profile_rounds", &S::profile_rounds, 1, "profiles redrawn, at most"),
          count_field("profile_combinations", &S::profile_combinations, 1,
                      "combinations the profiles re-optimise within, at most"),
          fraction_field("jacobian_step", &S::jacobian_step, "finite-difference step of the range"),
          positive_field("diverged_log_ratio", &S::diverged_log_ratio,
                         "log10 ratio a diverged cell scores"),
          positive_field("identified_rise", &S::identified_rise,
                         "a profile rising less than this is not pinned down")};
}

const TomlFormat<SearchPart>& search_format() {
  static const TomlFormat<SearchPart> format{"[search]", search_fields()};
  return format;
}

const TomlFormat<SearchPart>& quick_format() {
  static const TomlFormat<SearchPart> format = [] {
    TomlFormat<SearchPart> f{"[quick]", search_fields()};
    f.fields.push_back({"free", "a list of [free] keys", "only these are fitted (--quick)",
                        [](SearchPart& p, const toml::node& n, const TomlSite& site) {
                          p.free = strings_value(n, site, {}, true,
                                                 "a non-empty list of free keys (names)");
                          p.free_at = site.line;
                        }});
    f.fields.push_back({"seeds", "a whole number in 1..1000", "network seeds (--quick)",
                        [](SearchPart& p, const toml::node& n, const TomlSite& site) {
                          p.seeds = seeds_value(n, site);
                        }});
    return f;
  }();
  return format;
}

using TargetField = TomlField<TargetRow>;

TargetField target_text(const char* key, std::string TargetRow::*field, const char* meaning,
                        bool required) {
  return {key, "a string", meaning,
          [field](TargetRow& r, const toml::node& n, const TomlSite& site) {
            r.*field = string_value(n, site, "a string");
          },
          required};
}

const TomlFormat<TargetRow>& target_format() {
  static const TomlFormat<TargetRow> format{
      "[[target]]",
      {{"table", "a table number >= 1", "the row's table",
        [](TargetRow& r, const toml::node& n, const TomlSite& site) {
          r.table = int(whole_value(n, site, 1, 1 << 30, "a table number >= 1"));
        },
        true},
       {"gains", "a string", "the row's gain set",
        [](TargetRow& r, const toml::node& n, const TomlSite& site) {
          r.gains = string_value(n, site, "a string");
          if (r.gains.empty()) site.fail("expected a gain set (high or low)");
        },
        true},
       {"scheme", "a scheme name (`rct list`)", "the row's scheme",
        [](TargetRow& r, const toml::node& n, const TomlSite& site) {
          r.scheme = string_value(n, site, "a string");
          if (!schemes().contains(r.scheme))  // found by fuzzing (tests/fuzz)
            site.fail("unknown scheme '" + r.scheme + "'; valid: " + schemes().names_joined());
        },
        true},
       target_text("signal", &TargetRow::signal, "the row's training signal (default v)", false),
       {"measures", "a list of \"Ep\", \"Ev\", \"Ec\"", "the measures fitted (default: all three)",
        [](TargetRow& r, const toml::node& n, const TomlSite& site) {
          if (!n.is_array() || n.as_array()->empty()) site.fail("expected a non-empty list");
          r.cell.measures =
              strings_value(n, site, {"Ep", "Ev", "Ec"}, true, "\"Ep\", \"Ev\" or \"Ec\"");
        }},
       {"weight", "a number > 0", "the weight of each of its measures in the objective",
        [](TargetRow& r, const toml::node& n, const TomlSite& site) {
          r.cell.weight = number_value(n, site, "a number");
          if (r.cell.weight <= 0) site.fail("must be positive");
        }}}};
  return format;
}

const TomlFormat<FreeRow>& free_format() {
  const auto bound = [](bool upper) {
    return [upper](FreeRow& r, const toml::node& n, const TomlSite& site) {
      (upper ? r.p.hi : r.p.lo) = number_value(n, site, "a number");
      (upper ? r.has_hi : r.has_lo) = true;
    };
  };
  static const TomlFormat<FreeRow> format{
      "[free]",
      {{"lo", "a number", "the lower bound of a continuous parameter", bound(false)},
       {"hi", "a number", "the upper bound", bound(true)},
       {"scale", "\"log\" or \"linear\"", "the axis the search moves on (default linear)",
        [](FreeRow& r, const toml::node& n, const TomlSite& site) {
          r.scale = choice_value(n, site, {"log", "linear"}, "\"log\" or \"linear\"");
        }},
       {"values", "a list of numbers, booleans or strings", "a discrete parameter's choices",
        [](FreeRow& r, const toml::node& n, const TomlSite& site) {
          const toml::array* a = n.as_array();
          if (!a || a->empty()) site.fail("expected a non-empty list of choices");
          r.p.discrete = true;
          std::set<std::string> seen;
          for (const toml::node& e : *a) {
            const std::string v = toml_scalar_text(e).value_or("");
            if (v.empty()) site.fail("expected numbers, booleans or strings");
            if (!seen.insert(v).second) site.fail("value " + v + " listed twice");
            r.p.values.push_back(v);
          }
        }}}};
  return format;
}

using FileField = TomlField<CalibrationFile>;

FileField file_name_field(const char* key, std::optional<std::string> CalibrationFile::*field,
                          const char* meaning, bool required = false,
                          const char* missing = nullptr) {
  return {key,
          "a file name",
          meaning,
          [field](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
            const std::string s = string_value(n, site, "a file name");
            if (s.empty()) site.fail("expected a file name");
            f.*field = s;
          },
          required,
          nullptr,
          missing};
}

void read_targets(CalibrationFile& f, const toml::node& n, const TomlSite& site) {
  f.target.emplace();
  if (!n.is_array_of_tables()) return;  // refused with the file's other omissions
  for (const toml::node& e : *n.as_array()) {
    TargetRow row;
    row.site = site.at(e, "");
    target_format().read(*e.as_table(), row, row.site);
    f.target->push_back(std::move(row));
  }
}

void read_free(CalibrationFile& f, const toml::node& n, const TomlSite& site) {
  f.free.emplace();
  if (!n.is_table()) return;  // refused with the file's other omissions
  for (const auto& [k, v] : *n.as_table()) {
    FreeRow row;
    row.p.key = std::string(k.str());
    row.site = site.at(v, k.str());
    if (!v.is_table()) row.site.fail("expected { lo = , hi = , scale = } or { values = [...] }");
    free_format().read(*v.as_table(), row, row.site);
    f.free->push_back(std::move(row));
  }
}

TomlFormat<CalibrationFile> declare_calibration_format() {
  return {"calibration file",
          {file_name_field("experiment", &CalibrationFile::experiment,
                           "the experiment file to calibrate", true,
                           "experiment: missing (the experiment file to calibrate)"),
           file_name_field("targets", &CalibrationFile::targets,
                           "the values fitted to (default: the experiment's paper_values)"),
           {"eta", "\"paper\" or \"tuned\"",
            "network rows at the targets' own eta (paper), or every learning gain tuned",
            [](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
              f.gain_tuned =
                  choice_value(n, site, {"paper", "tuned"}, "\"paper\" or \"tuned\"") == "tuned";
            }},
           {"seeds", "a whole number in 1..1000", "seeded rows run at this many seeds (median)",
            [](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
              f.seeds = seeds_value(n, site);
            }},
           {"target", "[[target]] tables", "the cells fitted", read_targets, true, nullptr,
            "expected [[target]] entries (the cells to fit)"},
           {"free", "a table of key = { lo, hi, scale } or { values }",
            "the parameters fitted: `rct params` keys or paper_eta_scale", read_free, true, nullptr,
            "expected a [free] table (the parameters to fit)"},
           {"fixed", "a table of key = value", "values held, not fitted (`rct params` keys)",
            [](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
              f.fixed = table_assignments(table_value(n, site), "", site.origin);
            }},
           {"search", "a table ([search])", "the search's budget and stops",
            [](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
              f.search = &n;
              f.search_site = site;
            }},
           {"quick", "a table ([quick])", "a smaller budget (--quick), over [search]",
            [](CalibrationFile& f, const toml::node& n, const TomlSite& site) {
              f.quick = &n;
              f.quick_site = site;
            }}}};
}

}  // namespace

const TomlFormat<CalibrationFile>& calibration_format() {
  static const TomlFormat<CalibrationFile> format = declare_calibration_format();
  return format;
}

// The search read over `start` from its table at `site`, validated: the algorithm names and
// budgets as the tuner's (shared), each refusal at its algorithm's line.
SearchPart read_search(const toml::node& n, const TomlSite& site, const CalibrationSearch& start,
                       bool quick_table) {
  const TomlFormat<SearchPart>& format = quick_table ? quick_format() : search_format();
  SearchPart p{start, site.line, site.line, {}, site.line, std::nullopt};
  format.read(table_value(n, site), p, site);
  try {
    validate_search(
        p.search.global_algorithm,
        p.search.local_algorithm == kLeastSquares ? "LN_BOBYQA" : p.search.local_algorithm,
        p.search.global_evals, p.search.local_evals);
  } catch (const std::invalid_argument& e) {
    std::string why = e.what();
    const bool local = why.find("local algorithm") != std::string::npos;
    if (local)
      why += " (or \"" + std::string(kLeastSquares) + "\", Levenberg-Marquardt on the residuals)";
    throw ConfigError((local ? p.local_at : p.global_at) + ": " + site.key + ": " + why);
  }
  return p;
}

std::vector<TomlFormatDoc> calibration_file_docs() {
  return {
      {"calibration file",
       "`rct calibrate FILE`: which experiment, which of its cells are fitted, which "
       "parameters are free and within which bounds, and the search.",
       calibration_format().docs()},
      {"[[target]]", "A row of the experiment whose values are fitted.", target_format().docs()},
      {"[free]",
       "One free parameter: `\"key\" = { lo = , hi = , scale = }` or "
       "`{ values = [...] }`.",
       free_format().docs()},
      {"[search]", "The search's budget and stops.", search_format().docs()},
      {"[quick] (calibration)",
       "A smaller budget for --quick: [search]'s keys over [search], and `free`, "
       "`seeds`.",
       quick_format().docs()}};
}

}  // namespace rct
