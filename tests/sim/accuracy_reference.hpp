// The accuracy rule's runs (docs/performance.md): the uncompensated default run over one cycle,
// and its reference, CVODE at rtol 1e-10 on the generic recursive Newton–Euler dynamics, so that
// the closed form is checked by an independent evaluation as well as the integrators by a tighter
// one. A setting meets the rule when E_p, E_v and E_c agree with the reference's to 1e-6.
#pragma once

#include <algorithm>
#include <cmath>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"

namespace rct::test {

inline RunConfig accuracy_rule_run() {
  RunConfig c;
  c.scheme = "uncompensated";
  c.cycles = 1;
  c.measure_cycle = 1;
  return c;
}

inline RunConfig accuracy_rule_reference() {
  RunConfig ref = accuracy_rule_run();
  set_parameter(ref, "model.dynamics", "rne");
  set_parameter(ref, "integrator.rtol", "1e-10");
  set_parameter(ref, "integrator.atol_q_rad", "1e-12");
  set_parameter(ref, "integrator.atol_qd_rad_s", "1e-10");
  set_parameter(ref, "integrator.first_step_s", "0");
  return ref;
}

/// The largest relative deviation of e's E_p, E_v, E_c (sums of squares) from r's.
inline double accuracy_deviation(const RunResult& e, const RunResult& r) {
  const auto rel = [](const NormAccumulator& a, const NormAccumulator& b) {
    return std::abs(a.sum_squared() / b.sum_squared() - 1.0);
  };
  return std::max({rel(e.metrics.position, r.metrics.position),
                   rel(e.metrics.velocity, r.metrics.velocity),
                   rel(e.metrics.cartesian, r.metrics.cartesian)});
}

}  // namespace rct::test
