// What a run writes: one row of measures with its resolved parameters, and the time series.
#pragma once

#include <string>
#include <vector>

#include "rct/config/run_config.hpp"
#include "rct/sim/closed_loop.hpp"

namespace rct {

class AtomicFile;  // rct/io/atomic_file.hpp

/// Column names of metrics.csv: Ep,Ev,Ec (the selected reading), every variant, status,
/// diverged_at_s, samples, rhs_evaluations, wall_s, then every parameter key.
std::vector<std::string> metrics_columns();
std::vector<std::string> metrics_values(const RunConfig& cfg, const RunResult& r);
std::string metrics_csv(const RunConfig& cfg, const RunResult& r);

/// E_p and E_v of every cycle of a run in the configuration's reading (NaN for a cycle a
/// divergence left empty or cut short).
void cycle_measures(const RunConfig& cfg, const RunResult& r, std::vector<double>& ep,
                    std::vector<double>& ev);

/// A column's name in this version for `name` as an older rct wrote it (eta_tuned: gain_tuned;
/// the time series' qd_1, qdotd_1, xd: q_des_1, qdot_des_1, x_des); any other name unchanged.
std::string current_column_name(const std::string& name);

/// The measures in one line for a terminal.
std::string summary_line(const RunConfig& cfg, const RunResult& r);

/// The time series' columns: t, q_des_i, q_i, qdot_des_i, qdot_i, tau_i, tau_applied_i, x_des,
/// y_des, z_des, x, y, z, then nn_1..nn_outputs (i = 1..joints).
std::vector<std::string> timeseries_columns(int joints, int network_outputs);
/// The network outputs a time series of cfg's run has (0 for a scheme without a network).
int timeseries_network_outputs(const RunConfig& cfg);
/// One sample's values in timeseries_columns' order (NaN for network outputs it lacks), appended
/// to `out`.
void append_timeseries_values(const SampleRecord& r, int network_outputs, std::vector<double>& out);

/// The time series as CSV: every `stride`-th sample, starting with the first. Collected in memory
/// (text()), or with `file` streamed into it as the run goes (memory bounded by the file's buffer,
/// whatever the run's length); finish() then writes the rest, and the caller commits the file.
class TimeseriesCsv : public SampleObserver {
 public:
  TimeseriesCsv(int joints, int network_outputs, int stride = 1, AtomicFile* file = nullptr);
  void on_sample(const SampleRecord& r) override;
  /// The text collected (without `file`; with one, what is not yet passed on).
  const std::string& text() const { return text_; }
  void finish();

 private:
  int outputs_;
  int stride_;
  AtomicFile* file_;
  long seen_ = 0;
  std::vector<double> values_;  // one sample's, reused
  std::string text_;
};

}  // namespace rct
