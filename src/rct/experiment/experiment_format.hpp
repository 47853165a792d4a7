// The experiment file's keys declared once (params/toml_format.hpp), and the file as read:
// load_plan (experiment_file.cpp) resolves its rows, experiment_toml writes it back through the
// same declaration. Internal to the experiment reader; `rct formats experiment` prints it.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "rct/experiment/reproduce.hpp"
#include "rct/params/toml_format.hpp"

namespace rct {

/// A [[config]] row as its file gives it, and where (for what its resolution refuses).
struct ConfigRow {
  TableConfig tc;
  TomlSite site;
};

/// The experiment file as read: the plan's own keys and its rows before they are resolved against
/// [base] and the paper's values; for writing back, also a calibration's extra [base] keys and the
/// directory the file is written to (paper_values is written relative to it).
struct ExperimentFile {
  ExperimentPlan plan;
  std::vector<ConfigRow> rows;
  std::vector<Assignment> extra;
  std::filesystem::path dir;
};

/// The experiment file's top-level keys; its [[config]] and [converged] tables within.
const TomlFormat<ExperimentFile>& experiment_format();

}  // namespace rct
