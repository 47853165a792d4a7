#include "rct/experiment/experiment_format.hpp"

#include <charconv>

#include "rct/experiment/tuner_settings.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

namespace {

std::string scheme_value(const toml::node& n, const TomlSite& site) {
  const std::string s = string_value(n, site, "a string");
  if (!schemes().contains(s))
    site.fail("unknown scheme '" + s + "'; valid: " + schemes().names_joined());
  return s;
}

const char* const kMeasures = "\"Ep\", \"Ev\" or \"Ec\"";

std::string write_fitted(const ConfigRow& r) {
  if (r.tc.fitted.empty()) return "";
  std::string s = "fitted = [";
  for (std::size_t i = 0; i < r.tc.fitted.size(); ++i)
    s += (i ? ", " : "") + toml_value(r.tc.fitted[i]);
  return s + "]\n";
}

std::string write_set(const ConfigRow& r) {
  if (r.tc.own.empty()) return "";
  std::string s = "set = {";
  for (std::size_t i = 0; i < r.tc.own.size(); ++i)
    s += std::string(i ? ", " : " ") + toml_quoted_key(r.tc.own[i].key) + " = " +
         toml_value(r.tc.own[i].value);
  return s + " }\n";
}

TomlFormat<ConfigRow> declare_row_format() {
  return {
      "[[config]]",
      {{"table", "a table number >= 1", "the paper's table the row belongs to",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.table = int(whole_value(n, site, 1, 1 << 30, "a table number >= 1"));
        },
        true, [](const ConfigRow& r) { return "table = " + std::to_string(r.tc.table) + "\n"; }},
       {"gains", "a string", "the paper's gain set (as gains.set: high or low)",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.gains = string_value(n, site, "a string");
          if (r.tc.gains.empty()) site.fail("expected a gain set (high or low)");
        },
        true, [](const ConfigRow& r) { return "gains = " + toml_value(r.tc.gains) + "\n"; }},
       {"scheme", "a scheme name (`rct list`)", "the compensation scheme",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.scheme = scheme_value(n, site);
        },
        true, [](const ConfigRow& r) { return "scheme = " + toml_value(r.tc.scheme) + "\n"; }},
       {"signal", "a string", "the training signal of a network scheme (`rct list`)",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.signal = string_value(n, site, "a string");
        },
        false,
        [](const ConfigRow& r) {
          return r.tc.signal.empty() ? std::string() : "signal = " + toml_value(r.tc.signal) + "\n";
        }},
       {"eta", "\"tuned\" or a number >= 0",
        "the learning gain: tuned (eta for a network, the scheme's own gain for a baseline) "
        "or fixed; a fixed one applies to a network only",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          if (const auto s = n.value_exact<std::string>(); s && *s == "tuned") {
            r.tc.tuned = true;
          } else if (const auto d = n.is_number() ? n.value<double>() : std::nullopt;
                     d && *d >= 0) {
            r.tc.fixed_eta = *d;
          } else {
            site.fail("expected \"tuned\" or a number >= 0");
          }
        },
        false,
        // A baseline's learning gain is tuned too (eta = "tuned"); only a network's is fixed.
        [](const ConfigRow& r) {
          return r.tc.tuned     ? std::string("eta = \"tuned\"\n")
                 : r.tc.network ? "eta = " + toml_value(format_double(r.tc.fixed_eta)) + "\n"
                                : std::string();
        }},
       {"timeseries", "true or false", "write timeseries/<row>.csv for the figures",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.timeseries = bool_value(n, site, "true or false");
        },
        false,
        [](const ConfigRow& r) {
          return r.tc.timeseries ? std::string("timeseries = true\n") : std::string();
        }},
       {"fitted", std::string("a list of ") + kMeasures,
        "the measures of this row a calibration fitted (best.toml marks them)",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          r.tc.fitted = strings_value(n, site, {"Ep", "Ev", "Ec"}, false, kMeasures);
        },
        false, write_fitted},
       {"set", "a table of parameter keys (`rct params`)",
        "the row's own parameters, over [base] and under --set",
        [](ConfigRow& r, const toml::node& n, const TomlSite& site) {
          if (!n.is_table()) site.fail("expected a table of parameter keys");
          r.tc.own = table_assignments(*n.as_table(), "", site.origin);
        },
        false, write_set}}};
}

const TomlFormat<ConfigRow>& row_format() {
  static const TomlFormat<ConfigRow> format = declare_row_format();
  return format;
}

struct Converged {
  int cycles = 0;
  std::string reference;
};

const TomlFormat<Converged>& converged_format() {
  static const TomlFormat<Converged> format{
      "[converged]",
      {{"cycles", "a whole number of cycles >= 1",
        "each row's E_p and E_v as the median over its last this many cycles",
        [](Converged& c, const toml::node& n, const TomlSite& site) {
          c.cycles = int(whole_value(n, site, 1, 1000000, "a whole number of cycles >= 1"));
        },
        true},
       {"reference", "a scheme name (`rct list`)",
        "the row of this scheme in each table is the one the others are judged against",
        [](Converged& c, const toml::node& n, const TomlSite& site) {
          const auto s = n.value_exact<std::string>();
          if (!s || !schemes().contains(*s))
            site.fail("expected a scheme name; valid: " + schemes().names_joined());
          c.reference = *s;
        },
        true}}};
  return format;
}

// paper_values, resolved relative to the file that names it (the extended one, if it comes from
// there).
void read_paper_values_key(ExperimentFile& f, const toml::node& n, const TomlSite& site) {
  const std::string s = string_value(n, site, "a file name");
  const auto& from = n.source().path;
  const std::filesystem::path dir = from && !from->empty()
                                        ? std::filesystem::path(*from).parent_path()
                                        : std::filesystem::path(site.origin).parent_path();
  f.plan.paper_values = (dir / s).lexically_normal();
}

void read_titles(ExperimentFile& f, const toml::node& n, const TomlSite& site) {
  if (!n.is_table()) site.fail("expected a table of \"N\" = \"heading\"");
  for (const auto& [k, v] : *n.as_table()) {
    const TomlSite here = site.at(v, k.str());
    int t = 0;
    const auto [end, ec] = std::from_chars(k.str().data(), k.str().data() + k.str().size(), t);
    if (ec != std::errc() || end != k.str().data() + k.str().size() || t < 1)
      here.fail("expected a table number >= 1 as the key");
    f.plan.titles[t] = string_value(v, here, "a string");
  }
}

void read_rows(ExperimentFile& f, const toml::node& n, const TomlSite& site) {
  if (!n.is_array_of_tables()) site.fail("expected [[config]] entries");
  for (const toml::node& e : *n.as_array()) {
    ConfigRow row;
    row.site = site.at(e, "");
    row_format().read(*e.as_table(), row, row.site);
    f.rows.push_back(std::move(row));
  }
}

std::string write_paper_values(const ExperimentFile& f) {
  if (f.plan.paper_values.empty()) return "";
  return "paper_values = " +
         toml_value(std::filesystem::relative(std::filesystem::absolute(f.plan.paper_values),
                                              std::filesystem::absolute(f.dir))
                        .generic_string()) +
         "\n";
}

std::string write_converged(const ExperimentFile& f) {
  if (f.plan.converged_cycles <= 0) return "";
  std::string s = "\n[converged]\ncycles = " + std::to_string(f.plan.converged_cycles) + "\n";
  if (!f.plan.converged_reference.empty())
    s += "reference = " + toml_value(f.plan.converged_reference) + "\n";
  return s;
}

std::string write_titles(const ExperimentFile& f) {
  if (f.plan.titles.empty()) return "";
  std::string s = "\n[titles]\n";
  for (const auto& [n, title] : f.plan.titles)
    s += toml_quoted_key(std::to_string(n)) + " = " + toml_value(title) + "\n";
  return s;
}

std::string write_base(const ExperimentFile& f) {
  std::string s = "\n[base]\n";
  for (const Assignment& a : f.plan.base)
    s += toml_quoted_key(a.key) + " = " + toml_value(a.value) + "\n";
  if (!f.extra.empty()) s += "# fitted by rct calibrate\n";
  for (const Assignment& a : f.extra)
    s += toml_quoted_key(a.key) + " = " + toml_value(a.value) + "\n";
  return s;
}

std::string write_tuner(const ExperimentFile& f) {
  const TunerParams& t = f.plan.tuner;
  std::string s = "\n[tuner]\n";
  // The guard's keys only where set, the scale only when not log: experiment files written before
  // them stay as they were.
  for (const TunerSetting& setting : tuner_settings())
    if (written(setting, t)) s += setting.row.key + " = " + toml_value(setting.row.get(t)) + "\n";
  if (!t.bounds.empty()) {
    s += "\n[tuner.bounds]\n";
    for (const auto& [key, b] : t.bounds)
      s += toml_quoted_key(key) + " = [" + format_double(b.first) + ", " + format_double(b.second) +
           "]\n";
  }
  return s;
}

std::string write_rows(const ExperimentFile& f) {
  std::string s;
  for (const TableConfig& c : f.plan.configs)
    s += "\n[[config]]\n" + row_format().write(ConfigRow{c, {}});
  return s;
}

TomlFormat<ExperimentFile> declare_experiment_format() {
  return {
      "experiment file",
      {{"extends", "a file name", "an experiment file this one's keys are laid over",
        [](ExperimentFile&, const toml::node&, const TomlSite&) {}},  // merged by the reader
       {"paper_values", "a file name", "the paper's values (CSV) the tables are set beside",
        read_paper_values_key, false, write_paper_values},
       {"title", "a string", "tables.md's heading (default: the paper's)",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          f.plan.title = string_value(n, site, "a string");
        },
        false,
        [](const ExperimentFile& f) {
          return f.plan.title.empty() ? std::string()
                                      : "title = " + toml_value(f.plan.title) + "\n";
        }},
       {kPaperEtaScaleKey, "a positive number",
        "runs at the paper's eta use this multiple of it (the paper states no units)",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          const auto v = n.is_number() ? n.value<double>() : std::nullopt;
          if (!v || !(*v > 0) || !std::isfinite(*v)) site.fail("expected a positive number");
          f.plan.paper_eta_scale = *v;
        },
        false,
        [](const ExperimentFile& f) {
          return f.plan.paper_eta_scale == 1.0
                     ? std::string()
                     : std::string(kPaperEtaScaleKey) + " = " +
                           toml_value(format_double(f.plan.paper_eta_scale)) + "\n";
        }},
       {"claim_seeds", "a whole number in 1..1000",
        "every seeded row also runs at this many seeds; the claims are judged over them",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          f.plan.claim_seeds = int(whole_value(n, site, 1, 1000, "a whole number in 1..1000"));
        },
        false,
        [](const ExperimentFile& f) {
          return f.plan.claim_seeds == 1
                     ? std::string()
                     : "claim_seeds = " + std::to_string(f.plan.claim_seeds) + "\n";
        }},
       {"converged", "a table ([converged])", "the converged-level comparison (converged.csv)",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          Converged c;
          converged_format().read(table_value(n, site), c, site);
          f.plan.converged_cycles = c.cycles;
          f.plan.converged_reference = c.reference;
        },
        false, write_converged},
       {"titles", "a table of \"N\" = \"heading\"", "a heading per table (default: the paper's)",
        read_titles, false, write_titles},
       {"base", "a table of parameter keys (`rct params`)", "every row's parameters",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          f.plan.base = table_assignments(table_value(n, site), "", site.origin);
        },
        false, write_base},
       {"tuner", "a table ([tuner])", "the learning gain's search, for rows with eta = \"tuned\"",
        [](ExperimentFile& f, const toml::node& n, const TomlSite& site) {
          f.plan.tuner = tuner_from_toml(n, site, {});
        },
        false, write_tuner},
       {"config", "[[config]] tables", "the rows, at least one", read_rows, true, write_rows,
        "expected [[config]] entries"}}};
}

}  // namespace

const TomlFormat<ExperimentFile>& experiment_format() {
  static const TomlFormat<ExperimentFile> format = declare_experiment_format();
  return format;
}

std::vector<TomlFormatDoc> experiment_file_docs() {
  return {{"experiment file",
           "`rct reproduce FILE`: the rows of the tables and what they share. With `extends`, "
           "the other file's document with this one's keys laid over it ([base], [tuner], "
           "[titles] and [converged] key by key, any other key whole).",
           experiment_format().docs()},
          {"[[config]]", "One row of a table.", row_format().docs()},
          {"[converged]", "The converged-level comparison.", converged_format().docs()},
          {"[tuner]", "The search of each tuned row's learning gain (also a sweep's [tuner]).",
           tuner_format().docs()}};
}

}  // namespace rct
