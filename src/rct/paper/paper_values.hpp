// The paper's reported numbers (experiments/paper_tables.csv: its Tables 1-3, transcribed) and
// how a row of them is named.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "rct/metrics/measures.hpp"

namespace rct {

/// The paper's reported numbers for one configuration.
struct PaperValues {
  std::optional<double> eta, alpha;
  double ep = 0, ev = 0, ec = 0;
};

/// "table/gains/scheme/signal" (signal empty for a scheme without network).
std::string paper_key(int table, const std::string& gains, const std::string& scheme,
                      const std::string& signal);

/// Reads a values file in the layout of experiments/paper_tables.csv
/// (table,gains,KD,KP,scheme,signal,eta,alpha,Ep_rad,Ev_rad_s,Ec_m), keyed by paper_key. Throws
/// ConfigError naming file and line.
std::map<std::string, PaperValues> read_paper_values(const std::filesystem::path& file);

}  // namespace rct
