// residuals.md: a calibration's report for a reader (what was fitted, how far each cell moved,
// which parameters the targets pin down, and the held-out judgement).
#pragma once

#include <string>
#include <vector>

#include "rct/calibrate/calibration.hpp"

namespace rct::calibrate_detail {

/// One target or held-out cell measure before and after the fit (a row of cells.csv).
struct CellRow {
  std::size_t config;
  std::string role, row, measure;
  double target, before, after, lr_before, lr_after;
  double iqr_before, iqr_after;  // log10 decades over seeds
  int seeds, diverged_seeds_after;
};

/// The report; `rows` are the cells' rows, `wall_s` the calibration's wall time.
std::string residuals_md(const CalibrationSpec& spec, const CalibrationResult& r,
                         const std::vector<CellRow>& rows, double wall_s);

}  // namespace rct::calibrate_detail
