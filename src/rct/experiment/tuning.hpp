// Tuning a RunConfig's learning gain (eta for the network schemes, the scheme's own gain for the
// others): the bridge between the closed loop, the schemes' LearningGain and the tuner.
#pragma once

#include <optional>

#include "rct/config/assembly.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

/// The measure `name` (Ep, Ev, Ec) of a run in the configuration's reading.
double measure(const RunConfig& cfg, const RunResult& r, const std::string& name);

/// The gain `eta = "tuned"` tunes for cfg's scheme, or none.
std::optional<LearningGain> tuned_gain(const RunConfig& cfg);

/// Where the tuner searches log10(g): [tuner] log10_lo/hi for eta, a [tuner.bounds] entry for
/// another key, else the scheme's own interval.
Log10Interval search_interval(const TunerParams& p, const LearningGain& g);

/// Sets the gain g of cfg to value (every joint of a three-vector key).
void set_gain(RunConfig& cfg, const LearningGain& g, double value);

/// The gain's value in cfg (the first joint's of a three-vector key).
double gain_value(const RunConfig& cfg, const LearningGain& g);

/// The tuner's view of run r of cfg at gain `value`: the objective's measure, E_v, divergence.
TuneEvaluation evaluation_of(double value, const RunConfig& cfg, const RunResult& r,
                             const std::string& objective);

/// Tunes cfg's learning gain; returns the result (cfg itself is not changed). Throws
/// std::invalid_argument when the scheme has nothing to tune.
TuneResult tune_config(const RunConfig& cfg, const TunerParams& p);

/// Sets cfg's learning gain to the tuned value, or (every value diverged) to the lower end of the
/// interval, whose run diverges too and is reported as the result.
void apply_tuned(RunConfig& cfg, const TuneResult& t, const TunerParams& p);

/// A run's expected cost relative to others, for scheduling the longest first: samples simulated
/// times the simulations it takes (the tuner's budget when the gain is tuned). Wall time of a batch
/// is bound by its slowest item; starting those first shortens the tail.
double expected_cost(const RunConfig& cfg, bool tuned, const TunerParams& p);

/// The trace as CSV: value,objective,score,diverged,diverged_at_s.
std::string trace_csv(const TuneResult& r);

}  // namespace rct
