// The files `rct calibrate` writes: fit.csv, combinations.csv, profile.csv, identifiability.csv,
// cells.csv, residuals.md, best.toml.
#pragma once

#include <filesystem>
#include <optional>

#include "rct/calibrate/calibration.hpp"

namespace rct {

/// Writes every file into `out` (each atomically, all built before the first is written);
/// with `experiment_out`, best.toml is also written there (its paper_values path made relative to
/// that file's directory).
void write_calibration(const std::filesystem::path& out, const CalibrationSpec& spec,
                       const CalibrationResult& result, double wall_s,
                       const std::optional<std::filesystem::path>& experiment_out);

}  // namespace rct
