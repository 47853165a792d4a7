// The calibration file's keys declared once (params/toml_format.hpp), and the file as read:
// load_calibration (calibration_file.cpp) resolves its targets and free keys against the
// experiment. Internal to the calibration reader; `rct formats calibration` prints it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rct/calibrate/calibration_file.hpp"
#include "rct/params/toml_format.hpp"

namespace rct {

/// [search], or [quick] (which also takes `free` and `seeds`), as its file gives it; the
/// algorithms' lines and free_at are for the refusals of the search's validation.
struct SearchPart {
  CalibrationSearch search;
  std::string global_at, local_at;
  std::vector<std::string> free;
  std::string free_at;
  std::optional<int> seeds;
};

/// A [[target]] row as its file gives it.
struct TargetRow {
  int table = 0;
  std::string gains, scheme, signal = "v";
  TargetCell cell;
  TomlSite site;
};

/// A [free] entry as its file gives it.
struct FreeRow {
  FreeParameter p;
  bool has_lo = false, has_hi = false;
  std::string scale = "linear";
  TomlSite site;
};

/// The calibration file as read, before its targets and free keys are resolved against the
/// experiment; [search] and [quick] are read after, over the defaults and [search] in turn.
struct CalibrationFile {
  std::optional<std::string> experiment, targets;
  bool gain_tuned = false;
  std::optional<int> seeds;
  std::optional<std::vector<TargetRow>> target;
  std::optional<std::vector<FreeRow>> free;
  std::vector<Assignment> fixed;  ///< [fixed], as written
  /// Read after the file, [search] over the defaults and [quick] over [search]: they point into
  /// the document read, so are valid only while it lives.
  const toml::node* search = nullptr;
  const toml::node* quick = nullptr;
  TomlSite search_site, quick_site;
};

/// The calibration file's top-level keys; [[target]] and [free] within.
const TomlFormat<CalibrationFile>& calibration_format();

/// [search] (or, with `quick_table`, [quick]) read over `start` from its table at `site`, and
/// validated: the algorithm names and budgets as the tuner's, each refusal at its algorithm's line.
SearchPart read_search(const toml::node& n, const TomlSite& site, const CalibrationSearch& start,
                       bool quick_table);

}  // namespace rct
