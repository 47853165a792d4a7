// The calibration's true profiles: each continuous free parameter held at the points of a grid
// while the others are re-optimised, the optimum moved when a profile point beats it; and every
// free parameter's profile, interval and verdict from them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rct/calibrate/evaluator.hpp"

namespace rct::calibrate_detail {

/// What every phase of one calibration shares.
struct SearchContext {
  const CalibrationSpec& spec;
  const Evaluator& eval;
  std::vector<std::size_t> discrete, continuous;  ///< indices into spec.free
  const std::function<void(const CalibrationPoint&)>& on_point;
  int jobs;
};

/// The discrete values' combinations (the first free parameter varying slowest): the distinct
/// ones, and every one with its distinct representative (for the discrete profiles).
struct Combinations {
  std::vector<std::vector<std::string>> distinct, every;
  std::vector<std::size_t> representative;  ///< per `every` entry, its index into `distinct`
};

/// The continuous profiles' grid: per job (a continuous parameter within one near combination),
/// the best point at each grid value.
struct ProfileGrid {
  struct Job {
    std::size_t parameter, combination;
  };
  std::vector<Job> jobs;
  std::vector<std::vector<CalibrationPoint>> best;
};

/// The grid's point k of f's axis.
double grid_value(const FreeParameter& f, int k, int points);

/// Draws the profiles through result.best, up to profile_rounds times while a profile point
/// improves on it (the optimum moved there and polished first). Sets result's best, seed noise,
/// threshold, profile rounds, improvement and dropped combinations, and appends every point to
/// result.evaluations.
ProfileGrid draw_profiles(const SearchContext& ctx, CalibrationResult& result);

/// Every free parameter's profile, interval and verdict at result.best.
std::vector<Profile> profiles_of(const SearchContext& ctx, const Combinations& combos,
                                 const ProfileGrid& grid, const CalibrationResult& result);

/// A continuous profile's interval around the optimum: outward from it while the profile stays
/// within `threshold`, the crossing interpolated linearly on the axis; a bound where it never
/// leaves.
std::pair<double, double> interval_around(const std::vector<double>& axis,
                                          const std::vector<double>& objective, std::size_t at,
                                          double best, double threshold);

}  // namespace rct::calibrate_detail
