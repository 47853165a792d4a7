// ARKODE ERKStep (Dormand–Prince 5(4), Verner 6(5)) as the plant integrator: against a tight
// CVODE run under large torque jumps (where a stale first-same-as-last derivative would show), and
// in the closed loop against the CVODE reference.
#include "rct/sim/erk_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/sim/cvode_plant.hpp"

namespace rct {
namespace {

struct Deviation {
  double max_error;
  long rhs;
};

// 200 samples of 1 ms with a torque that flips sign every sample (large jumps at every boundary).
Deviation square_wave(const char* method, bool reset) {
  Chain3 plant = puma560();
  const JointVec q0 = Vec3(0.3, -0.4, 2.9), qd0 = Vec3(0.2, -0.1, 0.3);
  IntegratorParams tight;
  tight.rtol = 1e-12;
  tight.atol_q_rad = 1e-14;
  tight.atol_qd_rad_s = 1e-13;
  CvodePlant ref(ArmDynamics(plant), tight, q0, qd0, 0.0);
  IntegratorParams p;  // pinned to rtol 1e-8 (at tighter ones the stale run fails outright)
  p.rtol = 1e-8;
  p.atol_q_rad = 1e-10;
  p.atol_qd_rad_s = 1e-8;
  p.method = method;
  p.restart_each_sample = reset;
  const std::unique_ptr<PlantIntegrator> erk =
      make_plant_integrator(ArmDynamics(plant), p, q0, qd0, 0.0);
  double dev = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double s = k % 2 ? 1.0 : -1.0;
    const JointVec tau = s * Vec3(30.0, 80.0, 20.0);
    const double t1 = (k + 1) * 1e-3;
    EXPECT_TRUE(ref.advance(tau, t1));
    EXPECT_TRUE(erk->advance(tau, t1)) << erk->error();
    EXPECT_DOUBLE_EQ(erk->time(), t1);
    dev = std::max({dev, (erk->q() - ref.q()).cwiseAbs().maxCoeff(),
                    1e-2 * (erk->qd() - ref.qd()).cwiseAbs().maxCoeff()});
  }
  return {dev, erk->rhs_evaluations()};
}

TEST(ErkPlant, FollowsATightCvodeRunAcrossTorqueJumps) {
  for (const char* m : {"dopri", "verner"}) {
    const Deviation d = square_wave(m, true);
    // CVODE (Adams, rtol 1e-8) is 1.2e-8 rad off on this run; ERK at the same
    // tolerances 1.1e-8 (dopri) and 1e-7 rad (verner).
    EXPECT_LT(d.max_error, 3e-7) << m;
    EXPECT_GT(d.rhs, 200 * 6) << m;  // at least one step of 6+ stages per sample
  }
}

// Without the reset at the torque jump, ERKStep starts the next step from the derivative it kept
// (Dormand–Prince's last stage), computed with the old torque: the run is 100x worse (and takes
// twice the right-hand sides) than with the reset.
TEST(ErkPlant, AStaleFirstSameAsLastDerivativeIsCaught) {
  const Deviation with_reset = square_wave("dopri", true);
  const Deviation stale = square_wave("dopri", false);
  EXPECT_GT(stale.max_error, 30.0 * with_reset.max_error)
      << "stale " << stale.max_error << " vs reset " << with_reset.max_error;
}

}  // namespace
}  // namespace rct
