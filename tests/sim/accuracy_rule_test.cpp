// The accuracy rule every integrator setting offered must keep: on a short
// uncompensated run, E_p, E_v and E_c agree to 1e-6 relative with a reference run — CVODE at rtol
// 1e-10 on the generic recursive Newton–Euler dynamics, so the closed form is checked by an
// independent evaluation as well as the integrators by a tighter one. (Euler is offered as the
// paper era's scheme; it, RK4 with one step per sample, BDF, and the restart variants that keep
// the history, reuse the last step or let CVODE estimate the first step miss the rule by 2e-6 to
// 1e-5 on E_v and are documented as such in docs/performance.md.)
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "sim/accuracy_reference.hpp"

namespace rct {
namespace {

TEST(AccuracyRule, EveryAccurateIntegratorSettingAgreesWithTheReference) {
  const RunResult r = run_closed_loop(test::accuracy_rule_reference());
  ASSERT_FALSE(r.diverged);
  using Settings = std::vector<std::pair<std::string, std::string>>;
  const std::vector<Settings> offered{
      {},  // the defaults: CVODE Adams, closed-form dynamics, fixed first step
      {{"model.dynamics", "rne"}},
      {{"integrator.method", "dopri"}},
      {{"integrator.method", "verner"}},
      {{"integrator.method", "rk4"}, {"integrator.substeps", "2"}},
      {{"integrator.method", "rk4x2"}},  // the accurate fast path, by its name
  };
  for (const Settings& s : offered) {
    RunConfig c = test::accuracy_rule_run();
    std::string name = "defaults";
    for (const auto& [key, value] : s) {
      set_parameter(c, key, value);
      name = (name == "defaults" ? "" : name + " ") + key + "=" + value;
    }
    const RunResult e = run_closed_loop(c);
    ASSERT_FALSE(e.diverged) << name;
    EXPECT_LE(test::accuracy_deviation(e, r), 1e-6) << name;
  }
}

// The step-doubling check (rct run --check-steps) against the rule it stands for, on the
// uncompensated run the rule is defined on (one cycle, high gains): the bound (15) was set between
// rk4x2 (estimate 4.3, deviation 1.5e-7) and rk4 with one step (70, 6.8e-6); every other case is
// held out, its deviation from the rule's reference measured beside it (docs/performance.md).
// The check changes no result and no count, with or without a network learning.
TEST(AccuracyRule, TheStepCheckWarnsOnTheFixedStepSettingsOutsideTheRule) {
  struct Case {
    const char* method;
    int substeps;
    double T;
    bool warns;  // deviation from the rule's reference at that T
  };
  for (const Case& k : {Case{"rk4x2", 1, 1e-3, false},     // 1.5e-7 (the bound's lower point)
                        Case{"rk4", 1, 1e-3, true},        // 6.8e-6 (its upper point)
                        Case{"rk4x2", 1, 2e-3, true},      // 5.6e-6
                        Case{"rk4", 3, 2e-3, false},       // 8.0e-7 (estimate 11)
                        Case{"rk4", 6, 4e-3, false},       // 4.0e-7 (estimate 11)
                        Case{"rk4", 4, 4e-3, true},        // 2.8e-6 (estimate 162)
                        Case{"euler", 50, 1e-3, true}}) {  // 1.0e-4 (estimate 67)
    RunConfig c;
    c.scheme = "uncompensated";
    c.cycles = 1;
    c.measure_cycle = 1;
    c.sample_time_s = k.T;
    set_parameter(c, "integrator.method", k.method);
    set_parameter(c, "integrator.substeps", std::to_string(k.substeps));
    c.integrator.error_estimate = true;
    const RunResult checked = run_closed_loop(c);
    EXPECT_EQ(!checked.warning.empty(), k.warns)
        << k.method << " x" << k.substeps << " T=" << k.T << ": " << checked.warning;
  }
  for (const char* scheme : {"uncompensated", "B"}) {
    RunConfig c;
    c.scheme = scheme;
    set_parameter(c, "integrator.method", "rk4");
    const RunResult plain = run_closed_loop(c);
    c.integrator.error_estimate = true;
    const RunResult checked = run_closed_loop(c);
    EXPECT_TRUE(plain.warning.empty()) << scheme;
    EXPECT_FALSE(checked.warning.empty()) << scheme;
    EXPECT_EQ(checked.metrics.position.sum_squared(), plain.metrics.position.sum_squared())
        << scheme;
    EXPECT_EQ(checked.metrics.velocity.sum_squared(), plain.metrics.velocity.sum_squared())
        << scheme;
    EXPECT_EQ(checked.rhs_evaluations, plain.rhs_evaluations) << scheme;
    EXPECT_EQ(checked.integrator_steps, plain.integrator_steps) << scheme;
  }
}

}  // namespace
}  // namespace rct
