// The baselines' standard forms (issue 27), each against a sample computed by hand: Lewis'
// robustifying term, separate F and G and scaled inputs; Slotine–Li's normalised Gamma and
// composite update; the model-based ILC update; the wrapped Q-filter at the cycle boundary; and
// the arm reset between cycles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/control/compensator.hpp"
#include "rct/robot/arm_regressor.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/schemes/ilc.hpp"
#include "rct/schemes/ilc_q_filter.hpp"
#include "rct/schemes/lewis_nn.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/schemes/slotine_li.hpp"

namespace rct {
namespace {

RunConfig config(const std::string& scheme) {
  RunConfig c;
  c.scheme = scheme;
  return c;
}

// Lewis' network at one constant state, V starting at 0 (init_scale 0), by symmetry: every hidden
// unit sees the same input, so the layers stay W = (c r' on every hidden row; d r' on the bias
// row) and V = beta x 1' for three scalars that start at 0. Per sample, with gain = T F and gain_v
// = g_ratio gain: z = beta |x|^2, sigma = 1/(1 + e^-z), slope = sigma (1 - sigma);
//   f_hat = (h c sigma + d) r,  |Z_hat|_F^2 = (h c^2 + d^2) |r|^2 + h beta^2 |x|^2,
//   phi_tau = f_hat + K_Z (|Z_hat|_F + Z_B) r;
// then (their law, e-modification kappa) c <- c (1 - gain kappa |r|) + gain (sigma - slope z),
// d <- d (1 - gain kappa |r|) + gain, beta <- beta (1 - gain_v kappa |r|) + gain_v slope c |r|^2.
// A scalar recursion written from the law, not the matrix code; from sample 3 on the first layer
// has moved, and from sample 4 on its e-modification shrink (gain_v) counts too.
struct LewisByHand {
  int h = 6;
  double T = 1e-3, F = 50.0, g_ratio = 1.0, kappa = 0.01, kz = 0.0, zb = 0.0;
  JointVec r;
  Eigen::VectorXd x;  // the network's input as it sees it (scaled or not)

  std::vector<JointVec> samples(int n) const {
    const double gain = T * F, gain_v = gain * g_ratio, rn = r.norm(), xx = x.squaredNorm();
    double c = 0, d = 0, beta = 0;
    std::vector<JointVec> out;
    for (int k = 0; k < n; ++k) {
      const double z = beta * xx, sigma = 1.0 / (1.0 + std::exp(-z)), slope = sigma * (1 - sigma);
      const double z_norm = std::sqrt((h * c * c + d * d) * rn * rn + h * beta * beta * xx);
      out.push_back((h * c * sigma + d) * r + kz * (z_norm + zb) * r);
      const double b = slope * c * rn * rn;
      c = c * (1 - gain * kappa * rn) + gain * (sigma - slope * z);
      d = d * (1 - gain * kappa * rn) + gain;
      beta = beta * (1 - gain_v * kappa * rn) + gain_v * b;
    }
    return out;
  }
};

void expect_lewis_by_hand(RunConfig cfg, const LewisByHand& want, const JointReference& ref,
                          const TrackingError& err) {
  cfg.block<LewisParams>().init_scale = 0.0;
  cfg.block<LewisParams>().hidden = want.h;
  cfg.block<LewisParams>().gain = want.F;
  cfg.block<LewisParams>().g_ratio = want.g_ratio;
  cfg.block<LewisParams>().kappa = want.kappa;
  cfg.block<LewisParams>().kz = want.kz;
  cfg.block<LewisParams>().zb = want.zb;
  validate(cfg);
  const auto comp = make_compensator(*schemes().make("lewis_nn"), cfg, run_controller(cfg));
  const JointVec q = JointVec::Zero(), qd = JointVec::Zero();
  const std::vector<JointVec> by_hand = want.samples(8);
  for (int n = 0; n < 8; ++n) {
    Compensation c;
    comp->compensate(SampleView{n, n * want.T, want.T, ref, q, qd, err, cfg.gains}, c);
    const JointVec& w = by_hand[std::size_t(n)];
    EXPECT_LT((c.phi_tau - w).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + w.norm()))
        << "sample " << n << ": got " << c.phi_tau.transpose() << ", want " << w.transpose();
  }
}

struct LewisState {
  JointReference ref;
  TrackingError err{JointVec(0.01, -0.02, 0.03), JointVec(0.1, 0.2, -0.1), JointVec::Zero()};
  LewisState() {
    ref.q = JointVec(0.4, -1.1, 2.0);
    ref.qd = JointVec(0.3, -0.2, 0.5);
    ref.qdd = JointVec(-0.6, 0.9, 1.2);
  }
  JointVec r(const Gains& g) const { return err.ed + g.kp.cwiseQuotient(g.kd).cwiseProduct(err.e); }
  Eigen::VectorXd x(const std::array<double, 3>& s) const {
    Eigen::VectorXd v(16);
    v << err.e * s[0], err.ed * s[1], ref.q * s[0], ref.qd * s[1], ref.qdd * s[2], 1.0;
    return v;
  }
};

TEST(LewisNnForms, ThePlainLawOverThreeSamplesByHand) {
  const RunConfig cfg = config("lewis_nn");
  const LewisState st;
  LewisByHand want;
  want.r = st.r(cfg.gains);
  want.x = st.x({1.0, 1.0, 1.0});
  expect_lewis_by_hand(cfg, want, st.ref, st.err);
}

TEST(LewisNnForms, TheRobustifyingTermAtAStateWithNonzeroR) {
  const RunConfig cfg = config("lewis_nn");
  const LewisState st;
  LewisByHand want;
  want.kz = 2.0;
  want.zb = 5.0;
  want.r = st.r(cfg.gains);
  ASSERT_GT(want.r.norm(), 0.1);
  want.x = st.x({1.0, 1.0, 1.0});
  // The term is not small beside the network's own output at the second sample.
  EXPECT_GT(want.kz * want.zb * want.r.norm(), 0.5 * want.samples(2)[1].norm());
  expect_lewis_by_hand(cfg, want, st.ref, st.err);
}

TEST(LewisNnForms, SeparateFAndGAndScaledInputs) {
  RunConfig cfg = config("lewis_nn");
  cfg.block<LewisParams>().scale_inputs = true;
  const LewisState st;
  LewisByHand want;
  want.g_ratio = 40.0;  // the first layer learns 40 times faster, and leaks 40 times faster
  want.kz = 0.5;
  want.zb = 1.0;
  want.r = st.r(cfg.gains);
  std::array<double, 3> scale{};
  for (int i = 0; i < 3; ++i) scale[i] = cfg.input_scale[i] * cfg.input_gain;
  want.x = st.x(scale);
  ASSERT_GT(std::abs(want.x.squaredNorm() - st.x({1.0, 1.0, 1.0}).squaredNorm()), 0.5);
  expect_lewis_by_hand(cfg, want, st.ref, st.err);
}

// The regressor-normalised Gamma, from its definition: c_i (the mean square of column i over the
// period, sampled here at other times than the scheme's) times Gamma_ii is one constant g gamma
// over the excited columns, their Gamma's geometric mean is gamma, and the columns the circle does
// not excite (link 1's mass and first moments: joint 1's axis is vertical) are not adapted.
TEST(SlotineLiForms, TheNormalisedGammaEqualisesEachParametersTorqueRate) {
  const RunConfig cfg = config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  const ArmRegressor regressor(ct.model());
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
  const RunConfig cfg = config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  ArmParameters gamma;
  for (int i = 0; i < kArmParameters; ++i) gamma[i] = 0.5 + 3.0 * i;
  SlotineLiAdaptation probe(ct, 1.0, gamma, 0.0, 1.0);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = JointVec(0.3, -0.8, 1.2);
  ref.qd = JointVec(0.2, 0.1, -0.3);
  ref.qdd = JointVec(-0.5, 0.4, 0.9);
  const JointVec e(0.01, -0.02, 0.005), ed(0.3, 0.2, -0.4);
  const JointVec s = ed + lambda.cwiseProduct(e);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  ArmRegressorMatrix y;
  ArmRegressor(ct.model())
      .evaluate(q, qd, ref.qd + lambda.cwiseProduct(e), ref.qdd + lambda.cwiseProduct(ed), y);
  const ArmParameters theta0 = arm_parameters(ct.model());
  ArmParameters want = theta0;
  const double T = 1e-3;
  for (int i = 0; i < kArmParameters; ++i) want[i] += T * gamma[i] * y.col(i).dot(s);
  const TrackingError err{e, ed, JointVec::Zero()};
  Compensation c;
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
  const RunConfig cfg = config("slotine_li");
  const ComputedTorque ct = run_controller(cfg);
  const double T = 1e-3, rho = 0.02, gamma = 30.0;
  ArmParameters scale;
  for (int i = 0; i < kArmParameters; ++i) scale[i] = 0.2 + 0.1 * i;
  SlotineLiAdaptation probe(ct, gamma, scale, rho, 0.3);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  const ArmRegressor regressor(ct.model());
  JointReference ref0, ref1;
  ref0.q = JointVec(0.3, -0.8, 1.2);
  ref0.qd = JointVec(0.2, 0.1, -0.3);
  ref0.qdd = JointVec(-0.5, 0.4, 0.9);
  ref1.q = ref0.q + T * ref0.qd;
  ref1.qd = ref0.qd + T * ref0.qdd;
  ref1.qdd = JointVec(-0.49, 0.41, 0.88);
  const JointVec e0(0.01, -0.02, 0.005), ed0(0.3, 0.2, -0.4);
  const JointVec q0 = ref0.q - e0, qd0 = ref0.qd - ed0;
  const JointVec qdd_meas(-2.0, 1.5, 3.0);  // what the arm did over the interval
  const JointVec qd1 = qd0 + T * qdd_meas, q1 = q0 + T * 0.5 * (qd0 + qd1);
  const JointVec e1 = ref1.q - q1, ed1 = ref1.qd - qd1;
  const JointVec edd1 = ref1.qdd - qdd_meas;

  const auto y_at = [&](const JointReference& r, const JointVec& e, const JointVec& ed,
                        const JointVec& q, const JointVec& qd) {
    ArmRegressorMatrix y;
    regressor.evaluate(q, qd, r.qd + lambda.cwiseProduct(e), r.qdd + lambda.cwiseProduct(ed), y);
    return y;
  };
  const ArmParameters theta0 = arm_parameters(ct.model());
  const JointVec s0 = ed0 + lambda.cwiseProduct(e0), s1 = ed1 + lambda.cwiseProduct(e1);
  const ArmRegressorMatrix y0 = y_at(ref0, e0, ed0, q0, qd0), y1 = y_at(ref1, e1, ed1, q1, qd1);
  const ArmParameters theta_a = theta0 + T * gamma * scale.cwiseProduct(y0.transpose() * s0);
  ChainFrames<kJoints> f;
  forward_kinematics(ct.model(), q0, f);
  const JointVec tau0 = y0 * theta_a + mass_matrix(ct.model(), f) * cfg.gains.kd.cwiseProduct(s0);
  ArmRegressorMatrix w;
  const JointVec q_mid = 0.5 * (q0 + q1), qd_mid = 0.5 * (qd0 + qd1);
  regressor.evaluate(q_mid, qd_mid, qd_mid, qdd_meas, w);
  const JointVec eps = w * theta_a - tau0;
  const ArmParameters theta_b =
      theta_a + T * scale.cwiseProduct(gamma * (y1.transpose() * s1) - rho * (w.transpose() * eps));

  Compensation c;
  const TrackingError err0{e0, ed0, JointVec::Zero()}, err1{e1, ed1, edd1};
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
  RunConfig exact = config("test-composite-probe");
  exact.cycles = exact.measure_cycle = 1;
  exact.model_error.mass_scale = {1.0, 1.0, 1.0};
  exact.model_error.inertia_scale = {1.0, 1.0, 1.0};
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
  wrong.model_error.mass_scale = {0.8, 0.8, 0.8};
  wrong.model_error.inertia_scale = {0.8, 0.8, 0.8};
  wrong.model_error.friction_modelled = false;
  KeepsPredictionError::largest = 0;
  ASSERT_FALSE(run_closed_loop(wrong).diverged);
  EXPECT_LT(exact_eps, 1e-4);
  EXPECT_GT(KeepsPredictionError::largest, 1.0);
}

// The model-based ILC: cycle 2's phi_a at sample i is gamma (edd + K_D edot + K_P e) of sample
// i + 1 (Q-filter open, one-sample lead).
TEST(IlcForms, TheModelBasedUpdateAddsTheGainTimesTheLeadingV) {
  RunConfig cfg = config("ilc");
  cfg.task.period_s = 0.01;  // ten samples per cycle
  cfg.block<IlcParams>().gain = 0.7;
  cfg.block<IlcParams>().type = IlcType::kModel;
  cfg.block<IlcParams>().q_cutoff_hz = 1e9;
  const auto comp = make_compensator(*schemes().make("ilc"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(), JointVec::Zero(),
                           JointVec::Zero()};  // Eigen leaves {} unset
  const JointVec z = JointVec::Zero();
  const auto e_of = [](long k) { return JointVec(0.001 * k, -0.002, 0.0005 * k * k); };
  const auto ed_of = [](long k) { return JointVec(0.01, 0.003 * k, -0.02); };
  const auto edd_of = [](long k) { return JointVec(0.5 - 0.1 * k, 0.2, 0.03 * k); };
  const double T = 1e-3;
  std::vector<JointVec> second(10);
  for (long k = 0; k < 20; ++k) {
    const TrackingError err{e_of(k), ed_of(k), edd_of(k)};
    const SampleView v{k, k * T, T, ref, z, z, err, cfg.gains};
    if (k > 0) comp->learn(v);
    Compensation c;
    comp->compensate(v, c);
    if (k >= 10) second[k - 10] = c.phi_a;
  }
  for (long i = 0; i < 10; ++i) {
    const JointVec want = 0.7 * (edd_of(i + 1) + cfg.gains.kd.cwiseProduct(ed_of(i + 1)) +
                                 cfg.gains.kp.cwiseProduct(e_of(i + 1)));
    EXPECT_LT((second[i] - want).cwiseAbs().maxCoeff(), 1e-12) << "sample " << i;
  }
}

// The wrapped Q-filter is the forward-backward low-pass of the infinite periodic signal: here the
// same recursion run over 300 periods forward and then 300 backward, reading the middle ones. At
// the boundary a step between the cycle's last and first samples is smoothed on both sides, where
// the unwrapped filter leaves the first sample where it was.
TEST(IlcForms, TheWrappedQFilterIsThePeriodicSignalsFilterAtTheBoundary) {
  const int n = 9, periods = 300;
  const double a = 0.35;
  Eigen::MatrixXd x(2, n);
  for (int i = 0; i < n; ++i) {
    x(0, i) = i < 3 ? 1.0 : 0.0;  // a pulse at the start: its tail wraps to the end
    x(1, i) = std::sin(0.9 * i) + 0.1 * i;
  }
  Eigen::MatrixXd wrapped = x, open = x;
  zero_phase_lowpass(wrapped, a, true);
  zero_phase_lowpass(open, a, false);
  for (int j = 0; j < 2; ++j) {
    std::vector<double> f(std::size_t(n * periods));
    double y = 0;
    for (int k = 0; k < n * periods; ++k) f[std::size_t(k)] = y += a * (x(j, k % n) - y);
    y = 0;
    for (int k = n * periods - 1; k >= 0; --k) f[std::size_t(k)] = y += a * (f[std::size_t(k)] - y);
    const int mid = n * (periods / 2);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(wrapped(j, i), f[std::size_t(mid + i)], 1e-12) << "row " << j << " sample " << i;
  }
  // The pulse's filtered tail reaches the cycle's last sample only when wrapped.
  EXPECT_GT(wrapped(0, n - 1), 0.05);
  EXPECT_LT(open(0, n - 1), 0.5 * wrapped(0, n - 1));
  // A constant passes either way.
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(1, n, 2.5);
  zero_phase_lowpass(c, a, true);
  EXPECT_LT((c.array() - 2.5).abs().maxCoeff(), 1e-12);
}

// With the arm reset after every cycle and nothing learning, every cycle is the first one again:
// cycle 3's E_p equals cycle 1's to the integrator's tolerance; run on, the arm starts cycle 2
// from cycle 1's end state and its errors differ. With ILC, the reset run still learns.
TEST(ResetEachCycle, EveryCycleStartsAtTheStartState) {
  RunConfig cfg = config("uncompensated");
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

  RunConfig ilc = config("ilc");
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

// Each new form learns in the loop at a gain inside its tuner's interval, deterministically.
TEST(BaselineForms, EachLearnsAndIsDeterministic) {
  RunConfig unc_cfg = config("uncompensated");
  unc_cfg.cycles = unc_cfg.measure_cycle = 5;
  const double unc = run_closed_loop(unc_cfg).metrics.position.sum_squared();
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>>
      forms = {
          {"slotine_li", {{"adaptive.gamma", "1e4"}, {"adaptive.gamma_scaling", "regressor"}}},
          {"slotine_li",
           {{"adaptive.gamma", "1e4"},
            {"adaptive.gamma_scaling", "regressor"},
            {"adaptive.composite_weight", "1e-3"}}},
          {"lewis_nn",
           {{"lewis.gain", "1000"},
            {"lewis.kz", "0.5"},
            {"lewis.zb", "10"},
            {"lewis.g_ratio", "0.1"},
            {"lewis.scale_inputs", "true"}}},
          {"ilc", {{"ilc.gain", "0.5"}, {"ilc.type", "model"}, {"ilc.q_wrap", "true"}}},
      };
  for (const auto& [scheme, keys] : forms) {
    RunConfig cfg = config(scheme);
    cfg.cycles = cfg.measure_cycle = 5;
    std::string name = scheme;
    for (const auto& [k, v] : keys) {
      set_parameter(cfg, k, v);
      name += " " + k + "=" + v;
    }
    validate(cfg);
    const RunResult a = run_closed_loop(cfg), b = run_closed_loop(cfg);
    ASSERT_FALSE(a.diverged) << name << ": " << a.message;
    EXPECT_LT(a.metrics.position.sum_squared(), 0.01 * unc) << name;
    EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared()) << name;
    EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()) << name;
  }
}

TEST(BaselineForms, BadValuesAreOneLineErrorsNamingTheKey) {
  test::expect_refused_naming_the_key({{"lewis.kz", "-1"},
                                       {"lewis.kz", "nan"},
                                       {"lewis.zb", "-0.5"},
                                       {"lewis.g_ratio", "-1"},
                                       {"lewis.g_ratio", "inf"},
                                       {"lewis.scale_inputs", "yes"},
                                       {"adaptive.gamma_scaling", "unit"},
                                       {"adaptive.composite_weight", "-1"},
                                       {"adaptive.composite_cutoff_hz", "0"},
                                       {"adaptive.composite_cutoff_hz", "nan"},
                                       {"ilc.type", "inverse"},
                                       {"ilc.q_wrap", "2"},
                                       {"sim.reset_each_cycle", "sometimes"}});
}

}  // namespace
}  // namespace rct
