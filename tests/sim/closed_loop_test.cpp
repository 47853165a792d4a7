// The sampled closed loop against closed-form responses, a tighter integration, an independent
// RK4 loop, and the paper's qualitative gain effect.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/schemes/ilc.hpp"
#include "rct/sim/cvode_plant.hpp"
#include "rct/sim/erk_plant.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

RunConfig perfect_model(const std::string& gains) {
  RunConfig c;
  c.gains_set = gains;
  c.gains = gain_set(gains);
  c.model_error.mass_scale = Vec3(1, 1, 1);
  c.model_error.inertia_scale = Vec3(1, 1, 1);
  c.plant_friction = false;  // eq. 5 needs a smooth plant: Coulomb friction jumps within a sample
  return c;
}

struct Recorder : SampleObserver {
  std::vector<double> t;
  std::vector<JointVec> e, q, qd;
  void on_sample(const SampleRecord& r) override {
    t.push_back(r.t_s);
    e.push_back(r.ref->q - r.q);
    q.push_back(r.q);
    qd.push_back(r.qd);
  }
};

// With D = Dhat and h = hhat the error obeys eps'' + K_D eps' + K_P eps = 0 (eq. 5); the paper's
// gains are critically damped (w = sqrt(K_P), K_D = 2 w): eps(t) = (e0 + (e0' + w e0) t) e^{-wt}.
// Sampling with a zero-order hold perturbs this by O(w T) relative.
class AnalyticErrorResponse : public ::testing::TestWithParam<const char*> {};

TEST_P(AnalyticErrorResponse, JointErrorFollowsTheIdealSecondOrderEquation) {
  RunConfig c = perfect_model(GetParam());
  c.q0_offset_rad = Vec3(0.02, -0.015, 0.01);
  c.cycles = 1;
  const double w = std::sqrt(c.gains.kp[0]);
  ASSERT_DOUBLE_EQ(c.gains.kd[0], 2 * w);
  const auto max_deviation = [&](double T) {
    RunConfig cc = c;
    cc.sample_time_s = T;
    Recorder rec;
    const RunResult r = run_closed_loop(cc, &rec);
    EXPECT_FALSE(r.diverged);
    double dev = 0.0;
    for (std::size_t k = 0; k < rec.t.size(); ++k) {
      const JointVec e0 = -cc.q0_offset_rad;  // eps = q_d - q
      const JointVec expected = e0 * (1 + w * rec.t[k]) * std::exp(-w * rec.t[k]);
      dev = std::max(dev, (rec.e[k] - expected).cwiseAbs().maxCoeff());
    }
    return dev;
  };
  const double e0 = c.q0_offset_rad.cwiseAbs().maxCoeff();
  const double dev_1ms = max_deviation(1e-3);
  const double dev_quarter = max_deviation(0.25e-3);
  // Within the sampling error: a few w T of the initial error, and first order in T.
  EXPECT_LT(dev_1ms, 2.0 * w * 1e-3 * e0) << "w = " << w;
  EXPECT_LT(dev_quarter, 0.4 * dev_1ms);
  EXPECT_GT(dev_quarter, 0.1 * dev_1ms);  // the deviation really is the sampling, O(T)
}

INSTANTIATE_TEST_SUITE_P(PaperGains, AnalyticErrorResponse, ::testing::Values("high", "low"));

TEST(ClosedLoop, PerfectModelWithoutInitialErrorTracksAtTheSamplingFloor) {
  // What remains with a perfect model is the zero-order hold: the held torque lags the reference
  // by about T/2, a steady error of order T |qddd_d| / (2 K_P) with |qddd_d| < 2.5 rad/s^3 on the
  // circle. The bound allows ten times that estimate.
  for (const char* g : {"high", "low"}) {
    RunConfig c = perfect_model(g);
    const RunResult r1 = run_closed_loop(c);
    c.sample_time_s = 0.5e-3;
    const RunResult r2 = run_closed_loop(c);
    ASSERT_FALSE(r1.diverged);
    const double bound = 10 * 1e-3 * 2.5 / (2 * c.gains.kp[0]);
    EXPECT_LT(r1.metrics.position.max(), bound) << g;
    // Halving T halves the error (RMS ratio ~ 2): it is the sampling, not the integrator.
    const double ratio = r1.metrics.position.rms() / r2.metrics.position.rms();
    EXPECT_GT(ratio, 1.6) << g;
    EXPECT_LT(ratio, 2.5) << g;
  }
}

TEST(ClosedLoop, IntegrationAgreesWithATighterRunAndBdf) {
  RunConfig c;  // default model error: friction and model error make the loop non-trivial
  Recorder base, tight, bdf;
  run_closed_loop(c, &base);
  RunConfig ct = c;
  ct.integrator.rtol = 1e-10;
  ct.integrator.atol_q_rad = 1e-12;
  ct.integrator.atol_qd_rad_s = 1e-10;
  run_closed_loop(ct, &tight);
  RunConfig cb = c;
  cb.integrator.method = "bdf";
  run_closed_loop(cb, &bdf);
  // The restart options (docs/performance.md) must not change the answer either.
  Recorder kept, reused;
  RunConfig ck = c;
  ck.integrator.restart_each_sample = false;
  run_closed_loop(ck, &kept);
  RunConfig cr = c;
  cr.integrator.reuse_step = true;
  run_closed_loop(cr, &reused);
  ASSERT_EQ(base.q.size(), tight.q.size());
  ASSERT_EQ(kept.q.size(), tight.q.size());
  ASSERT_EQ(reused.q.size(), tight.q.size());
  ASSERT_EQ(bdf.q.size(), tight.q.size());
  double dev = 0.0, dev_bdf = 0.0, dev_kept = 0.0, dev_reused = 0.0;
  for (std::size_t k = 0; k < base.q.size(); ++k) {
    dev = std::max(dev, (base.q[k] - tight.q[k]).cwiseAbs().maxCoeff());
    dev_bdf = std::max(dev_bdf, (bdf.q[k] - tight.q[k]).cwiseAbs().maxCoeff());
    dev_kept = std::max(dev_kept, (kept.q[k] - tight.q[k]).cwiseAbs().maxCoeff());
    dev_reused = std::max(dev_reused, (reused.q[k] - tight.q[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(dev_kept, 1e-6);
  EXPECT_LT(dev_reused, 1e-6);
  // The errors measured are ~1e-2 rad uncompensated and ~1e-5 rad compensated; the integration
  // error stays below 1e-6 rad (it peaks where Coulomb friction turns over at qd = 0).
  EXPECT_LT(dev, 1e-6);
  EXPECT_LT(dev_bdf, 1e-6);
}

// The same sampled loop written independently: computed torque on the nominal model held over
// each sample, the plant integrated by classic RK4 with 20 sub-steps per sample.
TEST(ClosedLoop, AgreesWithAnIndependentFixedStepRk4Loop) {
  RunConfig c;
  c.cycles = 1;
  c.measure_cycle = 1;
  Recorder rec;
  run_closed_loop(c, &rec);

  Chain3 plant = puma560();
  plant.friction_smoothing_rad_s = c.friction_smoothing_rad_s;
  Chain3 nominal = plant;
  for (int i = 0; i < kJoints; ++i) {
    nominal.links[i].mass_kg *= 0.8;
    nominal.links[i].inertia_kgm2 *= 0.8;
  }
  nominal.include_friction = false;
  const PathTask task(plant, c.task);
  const double T = c.sample_time_s;
  const int sub = 20;
  const double h = T / sub;
  JointReference r0 = task.joint(0.0);
  JointVec q = r0.q, qd = r0.qd;
  double dev = 0.0;
  for (int k = 0; k < 4000; ++k) {
    dev = std::max(dev, (q - rec.q[k]).cwiseAbs().maxCoeff());
    const JointReference r = task.joint(k * T);
    const JointVec u =
        r.qdd + c.gains.kd.cwiseProduct(r.qd - qd) + c.gains.kp.cwiseProduct(r.q - q);
    const JointVec tau = inverse_dynamics(nominal, q, qd, u);
    const auto acc = [&](const JointVec& a, const JointVec& b) {
      return forward_dynamics(plant, a, b, tau);
    };
    for (int s = 0; s < sub; ++s) {
      test::rk4_step(acc, q, qd, h);
    }
  }
  EXPECT_LT(dev, 1e-6);
}

TEST(ClosedLoop, UncompensatedErrorIsFarLargerAtLowGains) {
  RunConfig high;
  RunConfig low;
  low.gains_set = "low";
  low.gains = gain_set("low");
  const RunResult rh = run_closed_loop(high), rl = run_closed_loop(low);
  ASSERT_FALSE(rh.diverged);
  ASSERT_FALSE(rl.diverged);
  EXPECT_GT(rl.metrics.position.sum_squared(), 50 * rh.metrics.position.sum_squared());
  EXPECT_GT(rh.metrics.position.sum_squared(), 0.1);  // the model error is really there
  EXPECT_EQ(rh.metrics.position.count(), 4000);       // samples P+T .. 2P
}

TEST(ClosedLoop, AbsurdGainsDivergeAsAResultWithItsTime) {
  RunConfig c;
  c.gains.kp = JointVec::Constant(kJoints, 1e7);  // K_P T^2 >> 1: the sampled loop is unstable
  c.gains.kd = JointVec::Constant(kJoints, 1e4);
  const RunResult r = run_closed_loop(c);
  EXPECT_TRUE(r.diverged);
  EXPECT_GT(r.diverged_at_s, 0.0);
  EXPECT_LT(r.diverged_at_s, 1.0);
  EXPECT_NE(r.message.find("diverged at t = "), std::string::npos) << r.message;
}

TEST(ClosedLoop, RejectsAPeriodThatIsNotAWholeNumberOfSamples) {
  RunConfig c;
  c.sample_time_s = 3e-3;
  EXPECT_THROW(run_closed_loop(c), std::invalid_argument);
}

}  // namespace
}  // namespace rct

namespace rct {
namespace {

// The shared reference table changes no bit: a run that computes its reference sample by sample
// (no table, as a run too long for memory does) has the very same measures and time series.
TEST(ClosedLoop, TheSharedReferenceGivesTheBitsOfTheComputedOne) {
  RunConfig c;
  c.scheme = "B";
  c.cycles = 3;
  c.task.shape = PathShape::kFigureEight;
  Recorder tabled, computed;
  const RunResult a = run_closed_loop(c, &tabled);
  const std::unique_ptr<AssembledRun> run = assemble_run(c);
  ASSERT_NE(run->loop.reference, nullptr);
  run->loop.reference.reset();
  const RunResult b = run_loop(run->loop, &computed);
  EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared());
  EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared());
  EXPECT_EQ(a.metrics.cartesian.sum_squared(), b.metrics.cartesian.sum_squared());
  ASSERT_EQ(tabled.q.size(), computed.q.size());
  for (std::size_t i = 0; i < tabled.q.size(); ++i) {
    ASSERT_EQ(tabled.q[i], computed.q[i]) << i;
    ASSERT_EQ(tabled.e[i], computed.e[i]) << i;
  }
}

// The fixed-size N_Vector changes no bit: CVODE Adams and ERKStep on it and on SUNDIALS' serial
// vector give the same measures, the same counts and the same time series.
TEST(ClosedLoop, TheFixedSizeVectorGivesTheSerialVectorsBits) {
  for (const char* method : {"adams", "dopri", "verner"})
    for (const char* gains : {"high", "low"}) {
      RunConfig c;
      c.scheme = "B";
      c.gains_set = gains;
      c.gains = gain_set(gains);
      set_parameter(c, "integrator.method", method);
      Recorder fixed, serial;
      const RunResult a = run_closed_loop(c, &fixed);
      // The same run with its plant swapped for one on the serial vector.
      const std::unique_ptr<AssembledRun> run = assemble_run(c);
      const ArmDynamics dynamics(plant_arm(c), c.dynamics);
      const JointVec &q0 = run->loop.q0, &qd0 = run->loop.qd0;
      if (c.integrator.method == "adams")
        run->loop.plant =
            std::make_unique<CvodePlant>(dynamics, c.integrator, q0, qd0, 0.0,
                                         CvodePlant::Multistep::kAdams, StateVector::kSerial);
      else
        run->loop.plant = std::make_unique<ErkPlant>(dynamics, c.integrator, q0, qd0, 0.0,
                                                     c.integrator.method == "dopri"
                                                         ? ErkPlant::Table::kDormandPrince
                                                         : ErkPlant::Table::kVerner,
                                                     StateVector::kSerial);
      const RunResult b = run_loop(run->loop, &serial);
      const std::string name = std::string(method) + " " + gains;
      EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared()) << name;
      EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()) << name;
      EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations) << name;
      EXPECT_EQ(a.integrator_steps, b.integrator_steps) << name;
      ASSERT_EQ(fixed.q.size(), serial.q.size()) << name;
      for (std::size_t i = 0; i < fixed.q.size(); ++i) {
        ASSERT_EQ(fixed.q[i], serial.q[i]) << name << " sample " << i;
        ASSERT_EQ(fixed.qd[i], serial.qd[i]) << name << " sample " << i;
      }
    }
}

// With the arm reset after every cycle and nothing learning, every cycle is the first one again:
// cycle 3's E_p equals cycle 1's to the integrator's tolerance; run on, the arm starts cycle 2
// from cycle 1's end state and its errors differ. With ILC, the reset run still learns.
TEST(ResetEachCycle, EveryCycleStartsAtTheStartState) {
  RunConfig cfg;
  cfg.cycles = cfg.measure_cycle = 3;
  cfg.reset_each_cycle = true;
  const RunResult reset = run_closed_loop(cfg);
  ASSERT_FALSE(reset.diverged) << reset.message;
  const double c1 = reset.cycle_position[0].sum_squared();
  EXPECT_NEAR(reset.cycle_position[2].sum_squared() / c1, 1.0, 1e-6);
  EXPECT_NEAR(reset.cycle_position[1].sum_squared() / c1, 1.0, 1e-6);
  cfg.reset_each_cycle = false;
  const RunResult on = run_closed_loop(cfg);
  EXPECT_GT(std::abs(on.cycle_position[1].sum_squared() / c1 - 1.0), 1e-4);

  RunConfig ilc;
  ilc.scheme = "ilc";
  ilc.cycles = ilc.measure_cycle = 4;
  ilc.reset_each_cycle = true;
  ilc.block<IlcParams>().gain = 0.5;
  ilc.block<IlcParams>().type = IlcType::kModel;
  ilc.block<IlcParams>().q_wrap = true;
  const RunResult r = run_closed_loop(ilc);
  ASSERT_FALSE(r.diverged) << r.message;
  for (std::size_t k = 1; k < 4; ++k)
    EXPECT_LT(r.cycle_position[k].sum_squared(), 0.5 * r.cycle_position[k - 1].sum_squared())
        << "cycle " << k + 1;
}

}  // namespace
}  // namespace rct
