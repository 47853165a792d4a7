// Slotine and Li's adaptive law (schemes/slotine_li.hpp): its law and update at a sample against
// an independent model, its estimate moving toward the plant's parameters, the normalised Gamma,
// the diagonal and composite updates by hand, and the prediction error as the torque model's.
#include "rct/schemes/slotine_li.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/control/compensator.hpp"
#include "rct/robot/arm_regressor.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/schemes/scheme.hpp"
#include "schemes/scheme_config.hpp"

namespace rct {
namespace {

// Slotine–Li at gamma = 0 on a state with s = edot + Lambda e = 0: qd_r = qd, so its torque is the
// nominal model's D qdd_r + h + f, by the Newton–Euler model, and phi_tau is that minus the plain
// computed-torque law's.
TEST(SlotineLi, ItsLawAtASampleIsTheNominalInverseDynamicsAtTheReferenceAcceleration) {
  RunConfig cfg = test::scheme_config("slotine_li");
  cfg.block<AdaptiveParams>().gamma = 0.0;
  const ComputedTorque ct = run_controller(cfg);
  const auto comp = make_compensator(*schemes().make("slotine_li"), cfg, ct);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = Vec3(0.3, -0.8, 1.2);
  ref.qd = Vec3(0.2, 0.1, -0.3);
  ref.qdd = Vec3(-0.5, 0.4, 0.9);
  const JointVec e = Vec3(0.01, -0.02, 0.005);
  const JointVec ed = -lambda.cwiseProduct(e);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  const TrackingError err{e, ed, JointVec::Zero(kJoints)};
  Compensation c(kJoints);
  comp->compensate(SampleView{0, 0.0, 1e-3, ref, q, qd, err, cfg.gains}, c);
  const ChainDynamics<kJoints> nominal(std::get<Chain3>(ct.model()));
  const JointVec want = nominal.inverse(q, qd, ref.qdd + lambda.cwiseProduct(ed));
  const JointVec got = c.phi_tau + ct.torque(q, qd, ref, Compensation(kJoints));
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-10 * want.norm());
  EXPECT_EQ(c.phi_a, JointVec::Zero(kJoints));
}

// Slotine–Li at gamma > 0 on a state with s != 0, two samples, against the law written out with
// an independent model: D(q) qdd_r + C(q, qd) qd_r + G(q) + f(qd) from the Newton–Euler mass
// matrix, the polarised velocity terms and the gravity and friction torques (not the regressor),
// plus Dhat K_D s; and the update theta_hat += T gamma Y' s by hand between the two samples.
TEST(SlotineLi, ItsLawAndUpdateAtAStateWithSlidingError) {
  RunConfig cfg = test::scheme_config("slotine_li");
  cfg.block<AdaptiveParams>().gamma = 50.0;
  const ComputedTorque ct = run_controller(cfg);
  const auto probe = std::make_unique<SlotineLiAdaptation>(ct, cfg.block<AdaptiveParams>().gamma);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = Vec3(0.3, -0.8, 1.2);
  ref.qd = Vec3(0.2, 0.1, -0.3);
  ref.qdd = Vec3(-0.5, 0.4, 0.9);
  const JointVec e = Vec3(0.01, -0.02, 0.005), ed = Vec3(0.3, 0.2, -0.4);
  const JointVec s = ed + lambda.cwiseProduct(e);
  ASSERT_GT(s.norm(), 0.1);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  const JointVec qd_r = ref.qd + lambda.cwiseProduct(e), qdd_r = ref.qdd + lambda.cwiseProduct(ed);
  const TrackingError err{e, ed, JointVec::Zero(kJoints)};
  const double T = 1e-3;

  // The nominal model's D qdd_r + C(q, qd) qd_r + G + f(qd), with C qd_r by polarisation.
  const Chain3 m = std::get<Chain3>(ct.model());
  ChainFrames<kJoints> f;
  forward_kinematics(m, q, f);
  const JointMat d = mass_matrix(m, f);
  const JointVec c_qdr =
      (coriolis_torque(m, f, JointVec(qd + qd_r)) - coriolis_torque(m, f, JointVec(qd - qd_r))) / 4;
  const JointVec y_theta0 = d * qdd_r + c_qdr + gravity_torque(m, f) + friction_torque(m, qd);
  const JointVec kd_s = cfg.gains.kd.cwiseProduct(s);
  const ArmParameters theta0 = arm_parameters(m);
  ArmRegressorMatrix y;
  ArmRegressor(m).evaluate(q, qd, qd_r, qdd_r, y);
  ASSERT_LT((y * theta0 - y_theta0).cwiseAbs().maxCoeff(), 1e-9 * y_theta0.norm());

  // Sample 1: the estimate moves by T gamma Y' s first, and the torque uses the moved estimate.
  const ArmParameters theta1 = theta0 + T * cfg.block<AdaptiveParams>().gamma * y.transpose() * s;
  Compensation c(kJoints);
  probe->compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_LT((probe->estimate() - theta1).cwiseAbs().maxCoeff(), 1e-12 * theta1.norm());
  const JointVec want1 =
      y_theta0 + T * cfg.block<AdaptiveParams>().gamma * y * (y.transpose() * s) + d * kd_s;
  const JointVec got1 = c.phi_tau + ct.torque(q, qd, ref, Compensation(kJoints));
  EXPECT_LT((got1 - want1).cwiseAbs().maxCoeff(), 1e-9 * want1.norm())
      << "got " << got1.transpose() << ", want " << want1.transpose();
  EXPECT_GT((d * kd_s).norm(), 0.01 * want1.norm());          // the K_D s term matters here
  EXPECT_GT((theta1 - theta0).norm(), 1e-3 * theta0.norm());  // and so does the update

  // Sample 2, same state: a second step of the same size.
  probe->compensate(SampleView{1, T, T, ref, q, qd, err, cfg.gains}, c);
  const ArmParameters theta2 = theta1 + T * cfg.block<AdaptiveParams>().gamma * y.transpose() * s;
  EXPECT_LT((probe->estimate() - theta2).cwiseAbs().maxCoeff(), 1e-12 * theta2.norm());
  const JointVec want2 = y * theta2 + d * kd_s;
  EXPECT_LT(
      (c.phi_tau + ct.torque(q, qd, ref, Compensation(kJoints)) - want2).cwiseAbs().maxCoeff(),
      1e-9 * want2.norm());
}

// Gamma = gamma I makes |theta_hat - theta|^2 / (2 gamma) + s'Ds/2 a Lyapunov function that falls
// while s != 0: the estimate ends nearer the plant's parameters than the nominal model it starts
// from. (It does not converge to them: the circle does not excite all 42; docs/baselines.md.)
// Runs Slotine–Li and keeps its final estimate (the loop destroys its compensator on return).
class KeepsEstimate final : public Compensator {
 public:
  KeepsEstimate(const ComputedTorque& ct, double gamma) : inner_(ct, gamma) {}
  ~KeepsEstimate() override { last = inner_.estimate(); }
  void learn(const SampleView& v) override { inner_.learn(v); }
  void compensate(const SampleView& v, Compensation& c) override { inner_.compensate(v, c); }
  static inline ArmParameters last = ArmParameters::Zero();

 private:
  SlotineLiAdaptation inner_;
};

struct ProbeSlotineLi : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    return std::make_unique<KeepsEstimate>(ctx.controller,
                                           ctx.parameters.get<AdaptiveParams>().gamma);
  }
};
RCT_REGISTER_SCHEME(ProbeSlotineLi, "test-slotine-probe", "test: Slotine-Li, estimate readable");

TEST(SlotineLi, ItsEstimateMovesTowardThePlantsParameters) {
  RunConfig cfg = test::scheme_config("test-slotine-probe");
  cfg.block<AdaptiveParams>().gamma = 100.0;
  cfg.cycles = 3;
  cfg.measure_cycle = 3;
  const RunResult r = run_closed_loop(cfg);
  ASSERT_FALSE(r.diverged) << r.message;
  const ArmParameters truth = arm_parameters(std::get<Chain3>(plant_arm(cfg)));
  const ArmParameters start = arm_parameters(std::get<Chain3>(run_controller(cfg).model()));
  const double before = (start - truth).norm(), after = (KeepsEstimate::last - truth).norm();
  EXPECT_LT(after, 0.8 * before) << "|theta_hat - theta| " << before << " -> " << after;
}

// The regressor-normalised Gamma, from its definition: c_i (the mean square of column i over the
// period, sampled here at other times than the scheme's) times Gamma_ii is one constant g gamma
// over the excited columns, their Gamma's geometric mean is gamma, and the columns the circle does
// not excite (link 1's mass and first moments: joint 1's axis is vertical) are not adapted.
TEST(SlotineLiForms, TheNormalisedGammaEqualisesEachParametersTorqueRate) {
  const RunConfig cfg = test::scheme_config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  const ArmRegressor regressor(std::get<Chain3>(ct.model()));
  const PathTask task(ct.model(), cfg.task);
  const double gamma = 7.0;
  const ArmParameters g = regressor_normalised_gamma(regressor, task, cfg.task.period_s, gamma);
  ArmParameters c = ArmParameters::Zero();
  ArmRegressorMatrix y;
  const int m = 1000;
  for (int i = 0; i < m; ++i) {
    const JointReference r = task.joint(cfg.task.period_s * (i + 0.5) / m);
    regressor.evaluate(r.q, r.qd, r.qd, r.qdd, y);
    c += y.colwise().squaredNorm().transpose() / m;
  }
  double log_sum = 0, product = 0;
  int excited = 0;
  for (int i = 0; i < kArmParameters; ++i) {
    if (g[i] == 0) continue;
    log_sum += std::log(g[i]);
    if (excited++ == 0) product = g[i] * c[i];
    EXPECT_NEAR(g[i] * c[i] / product, 1.0, 0.02) << arm_parameter_name(i);
  }
  EXPECT_NEAR(std::exp(log_sum / excited), gamma, 1e-9 * gamma);
  for (const char* name : {"m1", "mcx1", "mcy1", "mcz1"}) {
    int j = 0;
    while (arm_parameter_name(j) != name) ++j;
    EXPECT_EQ(g[j], 0.0) << name;
  }
  EXPECT_GT(excited, 30);
  double lo = INFINITY;
  for (int i = 0; i < kArmParameters; ++i)
    if (g[i] > 0) lo = std::min(lo, g[i]);
  EXPECT_GT(g.maxCoeff() / lo, 100.0);  // far from gamma I: the units differ
}

// One sample of the update with a diagonal Gamma: theta_hat += T Gamma (Y' s), element by element.
TEST(SlotineLiForms, TheUpdateWithADiagonalGamma) {
  const RunConfig cfg = test::scheme_config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  ArmParameters gamma;
  for (int i = 0; i < kArmParameters; ++i) gamma[i] = 0.5 + 3.0 * i;
  SlotineLiAdaptation probe(ct, 1.0, gamma, 0.0, 1.0);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = Vec3(0.3, -0.8, 1.2);
  ref.qd = Vec3(0.2, 0.1, -0.3);
  ref.qdd = Vec3(-0.5, 0.4, 0.9);
  const JointVec e = Vec3(0.01, -0.02, 0.005), ed = Vec3(0.3, 0.2, -0.4);
  const JointVec s = ed + lambda.cwiseProduct(e);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  ArmRegressorMatrix y;
  ArmRegressor(std::get<Chain3>(ct.model()))
      .evaluate(q, qd, ref.qd + lambda.cwiseProduct(e), ref.qdd + lambda.cwiseProduct(ed), y);
  const ArmParameters theta0 = arm_parameters(std::get<Chain3>(ct.model()));
  ArmParameters want = theta0;
  const double T = 1e-3;
  for (int i = 0; i < kArmParameters; ++i) want[i] += T * gamma[i] * y.col(i).dot(s);
  const TrackingError err{e, ed, JointVec::Zero(kJoints)};
  Compensation c(kJoints);
  probe.compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_LT((probe.estimate() - want).cwiseAbs().maxCoeff(), 1e-12 * want.norm());
  EXPECT_GT((want - theta0).norm(), 1e-3 * theta0.norm());
}

// Composite adaptation over two samples by hand, Gamma = gamma S. Sample 0 (no past interval):
// theta_a = theta0 + T Gamma (Y0' s0); the torque it holds is tau0 = Y0 theta_a + Dhat(q0) K_D s0,
// written out here with the Newton–Euler mass matrix. Sample 1: W = Y(q_mid, qd_mid, qd_mid, qdd_d
// - edd) at the interval's midpoint state, W_f = W and tau_f = tau0 (the filters start at their
// first inputs), eps = W theta_a - tau0, theta_b = theta_a + T S (gamma Y1' s1 - rho W' eps).
TEST(SlotineLiForms, TheCompositeUpdateOverTwoSamplesByHand) {
  const RunConfig cfg = test::scheme_config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  const double T = 1e-3, rho = 0.02, gamma = 30.0;
  ArmParameters scale;
  for (int i = 0; i < kArmParameters; ++i) scale[i] = 0.2 + 0.1 * i;
  SlotineLiAdaptation probe(ct, gamma, scale, rho, 0.3);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  const ArmRegressor regressor(std::get<Chain3>(ct.model()));
  JointReference ref0, ref1;
  ref0.q = Vec3(0.3, -0.8, 1.2);
  ref0.qd = Vec3(0.2, 0.1, -0.3);
  ref0.qdd = Vec3(-0.5, 0.4, 0.9);
  ref1.q = ref0.q + T * ref0.qd;
  ref1.qd = ref0.qd + T * ref0.qdd;
  ref1.qdd = Vec3(-0.49, 0.41, 0.88);
  const JointVec e0 = Vec3(0.01, -0.02, 0.005), ed0 = Vec3(0.3, 0.2, -0.4);
  const JointVec q0 = ref0.q - e0, qd0 = ref0.qd - ed0;
  const JointVec qdd_meas = Vec3(-2.0, 1.5, 3.0);  // what the arm did over the interval
  const JointVec qd1 = qd0 + T * qdd_meas, q1 = q0 + T * 0.5 * (qd0 + qd1);
  const JointVec e1 = ref1.q - q1, ed1 = ref1.qd - qd1;
  const JointVec edd1 = ref1.qdd - qdd_meas;

  const auto y_at = [&](const JointReference& r, const JointVec& e, const JointVec& ed,
                        const JointVec& q, const JointVec& qd) {
    ArmRegressorMatrix y;
    regressor.evaluate(q, qd, r.qd + lambda.cwiseProduct(e), r.qdd + lambda.cwiseProduct(ed), y);
    return y;
  };
  const ArmParameters theta0 = arm_parameters(std::get<Chain3>(ct.model()));
  const JointVec s0 = ed0 + lambda.cwiseProduct(e0), s1 = ed1 + lambda.cwiseProduct(e1);
  const ArmRegressorMatrix y0 = y_at(ref0, e0, ed0, q0, qd0), y1 = y_at(ref1, e1, ed1, q1, qd1);
  const ArmParameters theta_a = theta0 + T * gamma * scale.cwiseProduct(y0.transpose() * s0);
  ChainFrames<kJoints> f;
  forward_kinematics(std::get<Chain3>(ct.model()), q0, f);
  const JointVec tau0 =
      y0 * theta_a + mass_matrix(std::get<Chain3>(ct.model()), f) * cfg.gains.kd.cwiseProduct(s0);
  ArmRegressorMatrix w;
  const JointVec q_mid = 0.5 * (q0 + q1), qd_mid = 0.5 * (qd0 + qd1);
  regressor.evaluate(q_mid, qd_mid, qd_mid, qdd_meas, w);
  const JointVec eps = w * theta_a - tau0;
  const ArmParameters theta_b =
      theta_a + T * scale.cwiseProduct(gamma * (y1.transpose() * s1) - rho * (w.transpose() * eps));

  Compensation c(kJoints);
  const TrackingError err0{e0, ed0, JointVec::Zero(kJoints)}, err1{e1, ed1, edd1};
  probe.compensate(SampleView{0, 0.0, T, ref0, q0, qd0, err0, cfg.gains}, c);
  EXPECT_LT((probe.estimate() - theta_a).cwiseAbs().maxCoeff(), 1e-12 * theta_a.norm());
  probe.compensate(SampleView{1, T, T, ref1, q1, qd1, err1, cfg.gains}, c);
  EXPECT_LT((probe.prediction_error() - eps).cwiseAbs().maxCoeff(), 1e-9 * (1 + eps.norm()));
  EXPECT_LT((probe.estimate() - theta_b).cwiseAbs().maxCoeff(), 1e-12 * theta_b.norm());
  // The prediction term is not negligible beside the tracking term in this sample's step.
  EXPECT_GT((rho * (w.transpose() * eps)).norm(), 0.01 * gamma * (y1.transpose() * s1).norm());
}

// The composite law's prediction error is the torque model's error, measured independently of the
// estimate's use: with the nominal model exact (masses, inertias, friction) and gamma = 0, so that
// theta_hat stays the plant's parameters, eps = W_f theta_hat - tau_f stays at the discretisation
// level along a closed-loop run (the filters, the midpoint state and the measured acceleration at
// work: 5e-6 N m without friction); with the 20% mass error it is of the order of the torque
// error (tens of N m).
class KeepsPredictionError final : public Compensator {
 public:
  explicit KeepsPredictionError(const ComputedTorque& ct)
      : inner_(ct, 0.0, ArmParameters::Ones(), 1e-30, 1.0 - std::exp(-2.0 * M_PI * 20.0 * 1e-3)) {}
  void learn(const SampleView&) override {}
  void compensate(const SampleView& v, Compensation& c) override {
    inner_.compensate(v, c);
    if (v.k >= 2) largest = std::max(largest, inner_.prediction_error().norm());
  }
  static inline double largest = 0;

 private:
  SlotineLiAdaptation inner_;
};
struct ProbeComposite : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    return std::make_unique<KeepsPredictionError>(ctx.controller);
  }
};
RCT_REGISTER_SCHEME(ProbeComposite, "test-composite-probe", "test: composite prediction error");

TEST(SlotineLiForms, ThePredictionErrorIsTheTorqueModelsError) {
  RunConfig exact = test::scheme_config("test-composite-probe");
  exact.cycles = exact.measure_cycle = 1;
  exact.model_error.mass_scale = Vec3(1.0, 1.0, 1.0);
  exact.model_error.inertia_scale = Vec3(1.0, 1.0, 1.0);
  exact.model_error.friction_modelled = true;
  exact.plant_friction = false;
  KeepsPredictionError::largest = 0;
  ASSERT_FALSE(run_closed_loop(exact).diverged);
  const double exact_eps = KeepsPredictionError::largest;
  // With the (modelled) friction, a velocity reversal within one sample is where the midpoint
  // state's smoothed Coulomb torque differs from the interval's mean: 0.13 N m at most.
  exact.plant_friction = true;
  KeepsPredictionError::largest = 0;
  ASSERT_FALSE(run_closed_loop(exact).diverged);
  EXPECT_LT(KeepsPredictionError::largest, 0.2);
  RunConfig wrong = exact;
  wrong.model_error.mass_scale = Vec3(0.8, 0.8, 0.8);
  wrong.model_error.inertia_scale = Vec3(0.8, 0.8, 0.8);
  wrong.model_error.friction_modelled = false;
  KeepsPredictionError::largest = 0;
  ASSERT_FALSE(run_closed_loop(wrong).diverged);
  EXPECT_LT(exact_eps, 1e-4);
  EXPECT_GT(KeepsPredictionError::largest, 1.0);
}

}  // namespace
}  // namespace rct
