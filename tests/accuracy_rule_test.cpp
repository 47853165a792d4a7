// The accuracy rule every integrator setting offered must keep (issue 12): on a short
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

namespace rct {
namespace {

TEST(AccuracyRule, EveryAccurateIntegratorSettingAgreesWithTheReference) {
  RunConfig ref;
  ref.cycles = 1;
  ref.measure_cycle = 1;
  set_parameter(ref, "model.dynamics", "rne");
  set_parameter(ref, "integrator.rtol", "1e-10");
  set_parameter(ref, "integrator.atol_q_rad", "1e-12");
  set_parameter(ref, "integrator.atol_qd_rad_s", "1e-10");
  set_parameter(ref, "integrator.first_step_s", "0");
  const RunResult r = run_closed_loop(ref);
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
    RunConfig c;
    c.cycles = 1;
    c.measure_cycle = 1;
    std::string name = "defaults";
    for (const auto& [key, value] : s) {
      set_parameter(c, key, value);
      name = (name == "defaults" ? "" : name + " ") + key + "=" + value;
    }
    const RunResult e = run_closed_loop(c);
    ASSERT_FALSE(e.diverged) << name;
    EXPECT_NEAR(e.metrics.position.sum_squared() / r.metrics.position.sum_squared(), 1.0, 1e-6)
        << name;
    EXPECT_NEAR(e.metrics.velocity.sum_squared() / r.metrics.velocity.sum_squared(), 1.0, 1e-6)
        << name;
    EXPECT_NEAR(e.metrics.cartesian.sum_squared() / r.metrics.cartesian.sum_squared(), 1.0, 1e-6)
        << name;
  }
}

// The step-doubling check (rct run --check-steps) on the rule's own run: silent on the settings
// that keep the rule, a warning on those that miss it (rk4 one step, T = 2 ms), and no change to
// any result or count.
TEST(AccuracyRule, TheStepCheckWarnsExactlyOnTheFixedStepSettingsOutsideTheRule) {
  struct Case {
    const char* method;
    double T;
    bool warns;
  };
  for (const Case& k : {Case{"rk4x2", 1e-3, false}, Case{"rk4", 1e-3, true},
                        Case{"rk4x2", 2e-3, true}, Case{"euler", 1e-3, true}}) {
    for (const char* scheme : {"uncompensated", "B"}) {
      RunConfig c;
      c.scheme = scheme;
      c.sample_time_s = k.T;
      set_parameter(c, "integrator.method", k.method);
      const RunResult plain = run_closed_loop(c);
      c.integrator.error_estimate = true;
      const RunResult checked = run_closed_loop(c);
      const std::string name = std::string(k.method) + " T=" + std::to_string(k.T) + " " + scheme;
      EXPECT_EQ(!checked.warning.empty(), k.warns) << name << ": " << checked.warning;
      EXPECT_TRUE(plain.warning.empty()) << name;
      EXPECT_EQ(checked.metrics.position.sum_squared(), plain.metrics.position.sum_squared())
          << name;
      EXPECT_EQ(checked.metrics.velocity.sum_squared(), plain.metrics.velocity.sum_squared())
          << name;
      EXPECT_EQ(checked.rhs_evaluations, plain.rhs_evaluations) << name;
    }
  }
}

}  // namespace
}  // namespace rct
