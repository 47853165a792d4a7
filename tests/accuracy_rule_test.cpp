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

}  // namespace
}  // namespace rct
