// Tuning eta for a RunConfig: the bridge between the closed loop and the tuner.
#pragma once

#include "rct/sim/closed_loop.hpp"
#include "rct/tune/eta_tuner.hpp"

namespace rct {

/// The measure `name` (Ep, Ev, Ec) of a run in the configuration's reading.
double measure(const RunConfig& cfg, const RunResult& r, const std::string& name);

/// Tunes cfg.eta; returns the result (cfg itself is not changed).
TuneResult tune_config(const RunConfig& cfg, const TunerParams& p);

/// A run's expected cost relative to others, for scheduling the longest first: samples simulated
/// times the simulations it takes (the tuner's budget when eta is tuned). Wall time of a batch is
/// bound by its slowest item; starting those first shortens the tail.
double expected_cost(const RunConfig& cfg, bool tuned, const TunerParams& p);

/// The trace as CSV: eta,objective,score,diverged,diverged_at_s.
std::string trace_csv(const TuneResult& r);

}  // namespace rct
