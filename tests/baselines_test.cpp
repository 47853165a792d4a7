// The schemes from the field (slotine_li, lewis_nn, ilc; pid in pid_test.cpp): each law against a
// sample computed by hand or by an independent model, learning in the loop, determinism, bad gains.
#include <gtest/gtest.h>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/control/compensator.hpp"
#include "rct/robot/arm_regressor.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/schemes/ilc.hpp"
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

// Slotine–Li at gamma = 0 on a state with s = edot + Lambda e = 0: qd_r = qd, so its torque is the
// nominal model's D qdd_r + h + f, by the Newton–Euler model, and phi_tau is that minus the plain
// computed-torque law's.
TEST(SlotineLi, ItsLawAtASampleIsTheNominalInverseDynamicsAtTheReferenceAcceleration) {
  RunConfig cfg = config("slotine_li");
  cfg.block<AdaptiveParams>().gamma = 0.0;
  const ComputedTorque ct = run_controller(cfg);
  const auto comp = make_compensator(*schemes().make("slotine_li"), cfg, ct);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = JointVec(0.3, -0.8, 1.2);
  ref.qd = JointVec(0.2, 0.1, -0.3);
  ref.qdd = JointVec(-0.5, 0.4, 0.9);
  const JointVec e(0.01, -0.02, 0.005);
  const JointVec ed = -lambda.cwiseProduct(e);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  const TrackingError err{e, ed, JointVec::Zero()};
  Compensation c;
  comp->compensate(SampleView{0, 0.0, 1e-3, ref, q, qd, err, cfg.gains}, c);
  const ChainDynamics<kJoints> nominal(ct.model());
  const JointVec want = nominal.inverse(q, qd, ref.qdd + lambda.cwiseProduct(ed));
  const JointVec got = c.phi_tau + ct.torque(q, qd, ref, Compensation{});
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-10 * want.norm());
  EXPECT_EQ(c.phi_a, JointVec::Zero());
}

// Slotine–Li at gamma > 0 on a state with s != 0, two samples, against the law written out with
// an independent model: D(q) qdd_r + C(q, qd) qd_r + G(q) + f(qd) from the Newton–Euler mass
// matrix, the polarised velocity terms and the gravity and friction torques (not the regressor),
// plus Dhat K_D s; and the update theta_hat += T gamma Y' s by hand between the two samples.
TEST(SlotineLi, ItsLawAndUpdateAtAStateWithSlidingError) {
  RunConfig cfg = config("slotine_li");
  cfg.block<AdaptiveParams>().gamma = 50.0;
  const ComputedTorque ct = run_controller(cfg);
  const auto probe = std::make_unique<SlotineLiAdaptation>(ct, cfg.block<AdaptiveParams>().gamma);
  const JointVec lambda = cfg.gains.kp.cwiseQuotient(cfg.gains.kd);
  JointReference ref;
  ref.q = JointVec(0.3, -0.8, 1.2);
  ref.qd = JointVec(0.2, 0.1, -0.3);
  ref.qdd = JointVec(-0.5, 0.4, 0.9);
  const JointVec e(0.01, -0.02, 0.005), ed(0.3, 0.2, -0.4);
  const JointVec s = ed + lambda.cwiseProduct(e);
  ASSERT_GT(s.norm(), 0.1);
  const JointVec q = ref.q - e, qd = ref.qd - ed;
  const JointVec qd_r = ref.qd + lambda.cwiseProduct(e), qdd_r = ref.qdd + lambda.cwiseProduct(ed);
  const TrackingError err{e, ed, JointVec::Zero()};
  const double T = 1e-3;

  // The nominal model's D qdd_r + C(q, qd) qd_r + G + f(qd), with C qd_r by polarisation.
  const Chain3& m = ct.model();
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
  Compensation c;
  probe->compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_LT((probe->estimate() - theta1).cwiseAbs().maxCoeff(), 1e-12 * theta1.norm());
  const JointVec want1 =
      y_theta0 + T * cfg.block<AdaptiveParams>().gamma * y * (y.transpose() * s) + d * kd_s;
  const JointVec got1 = c.phi_tau + ct.torque(q, qd, ref, Compensation{});
  EXPECT_LT((got1 - want1).cwiseAbs().maxCoeff(), 1e-9 * want1.norm())
      << "got " << got1.transpose() << ", want " << want1.transpose();
  EXPECT_GT((d * kd_s).norm(), 0.01 * want1.norm());          // the K_D s term matters here
  EXPECT_GT((theta1 - theta0).norm(), 1e-3 * theta0.norm());  // and so does the update

  // Sample 2, same state: a second step of the same size.
  probe->compensate(SampleView{1, T, T, ref, q, qd, err, cfg.gains}, c);
  const ArmParameters theta2 = theta1 + T * cfg.block<AdaptiveParams>().gamma * y.transpose() * s;
  EXPECT_LT((probe->estimate() - theta2).cwiseAbs().maxCoeff(), 1e-12 * theta2.norm());
  const JointVec want2 = y * theta2 + d * kd_s;
  EXPECT_LT((c.phi_tau + ct.torque(q, qd, ref, Compensation{}) - want2).cwiseAbs().maxCoeff(),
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
  RunConfig cfg = config("test-slotine-probe");
  cfg.block<AdaptiveParams>().gamma = 100.0;
  cfg.cycles = 3;
  cfg.measure_cycle = 3;
  const RunResult r = run_closed_loop(cfg);
  ASSERT_FALSE(r.diverged) << r.message;
  const ArmParameters truth = arm_parameters(plant_arm(cfg));
  const ArmParameters start = arm_parameters(run_controller(cfg).model());
  const double before = (start - truth).norm(), after = (KeepsEstimate::last - truth).norm();
  EXPECT_LT(after, 0.8 * before) << "|theta_hat - theta| " << before << " -> " << after;
}

// Lewis' network with V = 0 (init_scale 0): every hidden unit gives 1/2 with slope 1/4, so the
// first sample's output is 0 (W = 0) and the update sets W = T F a r' with a = (1/2, ..., 1/2, 1);
// the second sample's output is W' sigma = T F r1 (hidden/4 + 1) and V stays 0 for one sample.
TEST(LewisNn, ItsFirstTwoSamplesByHand) {
  RunConfig cfg = config("lewis_nn");
  cfg.block<LewisParams>().init_scale = 0.0;
  cfg.block<LewisParams>().gain = 50.0;
  cfg.block<LewisParams>().hidden = 6;
  const auto comp = make_compensator(*schemes().make("lewis_nn"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(), JointVec::Zero(),
                           JointVec::Zero()};  // Eigen leaves {} unset
  const JointVec q = JointVec::Zero(), qd = JointVec::Zero();
  const TrackingError err{JointVec(0.01, -0.02, 0.03), JointVec(0.1, 0.2, -0.1), JointVec::Zero()};
  const JointVec r1 = err.ed + cfg.gains.kp.cwiseQuotient(cfg.gains.kd).cwiseProduct(err.e);
  const double T = 1e-3;
  Compensation c;
  comp->compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_EQ(c.phi_tau, JointVec::Zero());
  comp->compensate(SampleView{1, T, T, ref, q, qd, err, cfg.gains}, c);
  const JointVec want = T * cfg.block<LewisParams>().gain * (6 / 4.0 + 1.0) * r1;
  EXPECT_LT((c.phi_tau - want).cwiseAbs().maxCoeff(), 1e-14);
}

// ILC with the Q-filter open (cutoff far above the sample rate) and a one-sample lead: cycle 2's
// phi_a at sample i is gamma (K_P e + K_D edot) of sample i + 1 (for the last sample, the first
// of cycle 2, seen before the cycle closes).
TEST(Ilc, TheNextCycleAddsTheGainTimesTheLeadingError) {
  RunConfig cfg = config("ilc");
  cfg.task.period_s = 0.01;  // ten samples per cycle
  cfg.block<IlcParams>().gain = 0.5;
  cfg.block<IlcParams>().q_cutoff_hz = 1e9;
  const auto comp = make_compensator(*schemes().make("ilc"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(), JointVec::Zero(),
                           JointVec::Zero()};  // Eigen leaves {} unset
  const JointVec z = JointVec::Zero();
  const auto e_of = [](long k) { return JointVec(0.001 * k, -0.002, 0.0005 * k * k); };
  const auto ed_of = [](long k) { return JointVec(0.01, 0.003 * k, -0.02); };
  const double T = 1e-3;
  std::vector<JointVec> second(10);
  for (long k = 0; k < 20; ++k) {
    const TrackingError err{e_of(k), ed_of(k), z};
    const SampleView v{k, k * T, T, ref, z, z, err, cfg.gains};
    if (k > 0) comp->learn(v);
    Compensation c;
    comp->compensate(v, c);
    if (k < 10) {
      EXPECT_EQ(c.phi_a, z) << "first cycle, sample " << k;
    } else {
      second[k - 10] = c.phi_a;
    }
  }
  for (long i = 0; i < 10; ++i) {
    const JointVec want =
        0.5 * (cfg.gains.kp.cwiseProduct(e_of(i + 1)) + cfg.gains.kd.cwiseProduct(ed_of(i + 1)));
    EXPECT_LT((second[i] - want).cwiseAbs().maxCoeff(), 1e-12) << "sample " << i;
  }
}

TEST(Ilc, ItsErrorFallsCycleToCycleOnTheCircle) {
  RunConfig cfg = config("ilc");
  cfg.block<IlcParams>().gain = 0.3;
  cfg.cycles = 6;
  cfg.measure_cycle = 6;
  const RunResult r = run_closed_loop(cfg);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_EQ(r.cycle_position.size(), 6u);
  for (std::size_t c = 1; c < 6; ++c)
    EXPECT_LT(r.cycle_position[c].sum_squared(), 0.8 * r.cycle_position[c - 1].sum_squared())
        << "cycle " << c + 1;
}

// Every baseline learns: far below the uncompensated E_p at the high gains over the fifth cycle, at
// a gain inside its tuner's interval; and the same configuration gives the same bits.
TEST(Baselines, EachLearnsAndIsDeterministic) {
  RunConfig unc_cfg = config("uncompensated");
  unc_cfg.cycles = unc_cfg.measure_cycle = 5;
  const double unc = run_closed_loop(unc_cfg).metrics.position.sum_squared();
  for (const auto& [scheme, key, value] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"slotine_li", "adaptive.gamma", "1e4"},
           {"lewis_nn", "lewis.gain", "1000"},
           {"ilc", "ilc.gain", "1"}}) {
    RunConfig cfg = config(scheme);
    cfg.cycles = cfg.measure_cycle = 5;
    set_parameter(cfg, key, value);
    validate(cfg);
    const RunResult a = run_closed_loop(cfg), b = run_closed_loop(cfg);
    ASSERT_FALSE(a.diverged) << scheme << ": " << a.message;
    EXPECT_LT(a.metrics.position.sum_squared(), 0.01 * unc) << scheme;
    EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared()) << scheme;
    EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()) << scheme;
    const auto gain = scheme_learning_gain(scheme);
    ASSERT_TRUE(gain) << scheme;
    EXPECT_EQ(gain->key, key);
  }
}

TEST(Baselines, BadGainsAreOneLineErrorsNamingTheKey) {
  test::expect_refused_naming_the_key({{"pid.ki", "-1"},
                                       {"pid.ki", "nan"},
                                       {"pid.integral_limit_rad_s", "0"},
                                       {"adaptive.gamma", "-1"},
                                       {"adaptive.gamma", "nan"},
                                       {"lewis.gain", "-2"},
                                       {"lewis.gain", "nan"},
                                       {"lewis.kappa", "-0.1"},
                                       {"lewis.hidden", "0"},
                                       {"lewis.init_scale", "-1"},
                                       {"ilc.gain", "-0.5"},
                                       {"ilc.gain", "nan"},
                                       {"ilc.q_cutoff_hz", "0"},
                                       {"ilc.lead_samples", "0"},
                                       {"ilc.type", "q"}});
}

}  // namespace
}  // namespace rct
