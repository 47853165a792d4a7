// A run's configuration made into the parts the loop runs (sim/closed_loop.hpp): the plant, the
// nominal model and controller, the task, the servo, and the scheme's compensator.
#pragma once

#include <memory>

#include "rct/config/run_config.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/sim/closed_loop.hpp"

namespace rct {

/// The plant's arm without payload: cfg's robot with the configuration's friction settings.
AnyChain plant_arm(const RunConfig& cfg);

/// The run's computed-torque controller: cfg's gains on the nominal model of plant_arm(cfg).
ComputedTorque run_controller(const RunConfig& cfg);

/// The learning of the paper's networks as cfg sets it (input scales times network.input_gain).
NetworkLearning network_learning(const RunConfig& cfg);

/// The compensator `scheme` makes for cfg's run with `controller` (which must outlive it): what
/// assemble_run does, for tests and tools that drive a compensator by hand.
std::unique_ptr<Compensator> make_compensator(const Scheme& scheme, const RunConfig& cfg,
                                              const ComputedTorque& controller);

/// One run, ready: the scheme outlives the loop whose compensator it made.
struct AssembledRun {
  std::unique_ptr<Scheme> scheme;
  ClosedLoop loop;
};

/// Builds cfg's run. Throws std::invalid_argument for a configuration the loop cannot run
/// (unknown scheme or signal, a period that is not a whole number of samples, an unreachable
/// path, ...).
std::unique_ptr<AssembledRun> assemble_run(const RunConfig& cfg);

/// assemble_run, then run_loop; wall_s covers both.
RunResult run_closed_loop(const RunConfig& cfg, SampleObserver* observer = nullptr);

}  // namespace rct
