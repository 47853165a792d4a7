#include "rct/paper/paper_values.hpp"

#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/io/number_text.hpp"
#include "rct/params/parameter_row.hpp"

namespace rct {

std::string paper_key(int table, const std::string& gains, const std::string& scheme,
                      const std::string& signal) {
  return std::to_string(table) + "/" + gains + "/" + scheme + "/" + signal;
}

std::map<std::string, PaperValues> read_paper_values(const std::filesystem::path& file) {
  const auto text = read_text_file(file);
  if (!text) throw ConfigError("cannot read paper values " + file.string());
  std::vector<std::vector<std::string>> rows;
  try {
    rows = parse_csv(*text, file.string());
  } catch (const std::runtime_error& e) {
    throw ConfigError(e.what());
  }
  const std::vector<std::string> expected = {"table",  "gains",    "KD",  "KP",
                                             "scheme", "signal",   "eta", "alpha",
                                             "Ep_rad", "Ev_rad_s", "Ec_m"};
  if (rows.empty() || rows[0] != expected)
    throw ConfigError(file.string() + ":1: unexpected header (want " +
                      "table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m)");
  std::map<std::string, PaperValues> m;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string>& c = rows[i];
    const std::string at = file.string() + ":" + std::to_string(i + 1);
    if (c.size() == 1 && c[0].empty()) continue;  // a blank line
    if (c.size() != expected.size()) throw ConfigError(at + ": expected 11 cells");
    PaperValues p;
    int table = 0;
    // Strictly: whole cells, finite; the measures positive (a calibration takes their logs), eta
    // and alpha not negative.
    const auto number = [&](std::size_t i, bool positive) {
      double v = 0;
      try {
        v = parse_finite(c[i]);
      } catch (const std::invalid_argument&) {
        throw ConfigError(at + ": " + expected[i] + ": malformed number");
      }
      if (positive ? !(v > 0) : v < 0)
        throw ConfigError(at + ": " + expected[i] + ": must be " +
                          (positive ? "positive" : "non-negative"));
      return v;
    };
    try {
      table = whole_number_as<int>(c[0]);
    } catch (const std::invalid_argument&) {
      throw ConfigError(at + ": table: expected a whole number");
    }
    if (table < 1) throw ConfigError(at + ": table: expected a table number >= 1");
    if (!c[6].empty()) p.eta = number(6, false);
    if (!c[7].empty()) p.alpha = number(7, false);
    p.ep = number(8, true);
    p.ev = number(9, true);
    p.ec = number(10, true);
    // K_D and K_P: not read, and may be empty; a garbled one is a garbled row.
    if (!c[2].empty()) (void)number(2, true);
    if (!c[3].empty()) (void)number(3, true);
    const std::string key = paper_key(table, c[1], c[4], c[5]);
    if (!m.emplace(key, p).second)  // two values for one cell: which is meant?
      throw ConfigError(at + ": a second row for " + key);
  }
  return m;
}

}  // namespace rct
