// Tuning eta for a RunConfig: the bridge between the closed loop and the tuner.
#pragma once

#include "rct/sim/closed_loop.hpp"
#include "rct/tune/eta_tuner.hpp"

namespace rct {

/// The measure `name` (Ep, Ev, Ec) of a run in the configuration's reading.
double measure(const RunConfig& cfg, const RunResult& r, const std::string& name);

/// Tunes cfg.eta; returns the result (cfg itself is not changed).
TuneResult tune_config(const RunConfig& cfg, const TunerParams& p);

/// The trace as CSV: eta,objective,score,diverged,diverged_at_s.
std::string trace_csv(const TuneResult& r);

}  // namespace rct
