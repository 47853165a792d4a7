// The calibration's search over some of the continuous free parameters, the others held: NLopt's
// global and local algorithms, or Levenberg-Marquardt on the weighted residuals, with every point
// it evaluates kept.
#pragma once

#include <exception>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "rct/calibrate/evaluator.hpp"

namespace rct::calibrate_detail {

/// An NLopt search over some of the continuous parameters (`dims`), the other parameters held at
/// `values`: a combination's search (dims = every continuous parameter) or a profile point's
/// re-optimisation (dims = all but the profiled one).
struct LocalSearch {
  const Evaluator& eval;
  const CalibrationSpec& spec;
  std::size_t combination;
  std::vector<std::string> values;  ///< held values; the dims are overwritten per point
  std::vector<std::size_t> dims;
  int cell_jobs;
  const std::function<void(const CalibrationPoint&)>& on_point;

  std::map<std::string, std::size_t> cache{};  ///< DIRECT and BOBYQA revisit points
  std::vector<CalibrationPoint> points{};
  std::size_t best = 0;
  std::string phase{};
  int start = -1;
  std::exception_ptr failure{};  ///< an exception inside NLopt's callback, rethrown after it

  /// The search axis' bounds of dimension j.
  double lo(std::size_t j) const;
  double hi(std::size_t j) const;
  /// The dims' values on their axes.
  std::vector<double> axes_of(const std::vector<std::string>& v) const;
  double score(const std::vector<double>& x);
  std::size_t point_at(const std::vector<double>& x);
  bool least_squares(int evals, std::vector<double> x, int* counted);
  static double callback(const std::vector<double>& x, std::vector<double>& grad, void* data);
  bool optimise(const std::string& algorithm, int evals, std::vector<double> x0, bool local,
                int* used = nullptr);
  std::vector<std::vector<double>> distinct_best(int count, double separation) const;
  bool refine(int evals, std::vector<double> x0);
  CombinationSummary run_combination();
};

}  // namespace rct::calibrate_detail
