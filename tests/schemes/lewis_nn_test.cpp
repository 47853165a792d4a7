// Lewis' neural-network controller (schemes/lewis_nn.hpp): its first samples by hand, the plain
// law over three samples, the robustifying term, separate F and G and scaled inputs.
#include "rct/schemes/lewis_nn.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/control/compensator.hpp"
#include "rct/schemes/scheme.hpp"
#include "schemes/scheme_config.hpp"

namespace rct {
namespace {

// Lewis' network with V = 0 (init_scale 0): every hidden unit gives 1/2 with slope 1/4, so the
// first sample's output is 0 (W = 0) and the update sets W = T F a r' with a = (1/2, ..., 1/2, 1);
// the second sample's output is W' sigma = T F r1 (hidden/4 + 1) and V stays 0 for one sample.
TEST(LewisNn, ItsFirstTwoSamplesByHand) {
  RunConfig cfg = test::scheme_config("lewis_nn");
  cfg.block<LewisParams>().init_scale = 0.0;
  cfg.block<LewisParams>().gain = 50.0;
  cfg.block<LewisParams>().hidden = 6;
  const auto comp = make_compensator(*schemes().make("lewis_nn"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(kJoints), JointVec::Zero(kJoints),
                           JointVec::Zero(kJoints)};  // Eigen leaves {} unset
  const JointVec q = JointVec::Zero(kJoints), qd = JointVec::Zero(kJoints);
  const TrackingError err{Vec3(0.01, -0.02, 0.03), Vec3(0.1, 0.2, -0.1), JointVec::Zero(kJoints)};
  const JointVec r1 = err.ed + cfg.gains.kp.cwiseQuotient(cfg.gains.kd).cwiseProduct(err.e);
  const double T = 1e-3;
  Compensation c(kJoints);
  comp->compensate(SampleView{0, 0.0, T, ref, q, qd, err, cfg.gains}, c);
  EXPECT_EQ(c.phi_tau, JointVec::Zero(kJoints));
  comp->compensate(SampleView{1, T, T, ref, q, qd, err, cfg.gains}, c);
  const JointVec want = T * cfg.block<LewisParams>().gain * (6 / 4.0 + 1.0) * r1;
  EXPECT_LT((c.phi_tau - want).cwiseAbs().maxCoeff(), 1e-14);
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
  const JointVec q = JointVec::Zero(kJoints), qd = JointVec::Zero(kJoints);
  const std::vector<JointVec> by_hand = want.samples(8);
  for (int n = 0; n < 8; ++n) {
    Compensation c(kJoints);
    comp->compensate(SampleView{n, n * want.T, want.T, ref, q, qd, err, cfg.gains}, c);
    const JointVec& w = by_hand[std::size_t(n)];
    EXPECT_LT((c.phi_tau - w).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + w.norm()))
        << "sample " << n << ": got " << c.phi_tau.transpose() << ", want " << w.transpose();
  }
}

struct LewisState {
  JointReference ref;
  TrackingError err{Vec3(0.01, -0.02, 0.03), Vec3(0.1, 0.2, -0.1), JointVec::Zero(kJoints)};
  LewisState() {
    ref.q = Vec3(0.4, -1.1, 2.0);
    ref.qd = Vec3(0.3, -0.2, 0.5);
    ref.qdd = Vec3(-0.6, 0.9, 1.2);
  }
  JointVec r(const Gains& g) const { return err.ed + g.kp.cwiseQuotient(g.kd).cwiseProduct(err.e); }
  Eigen::VectorXd x(const std::array<double, 3>& s) const {
    Eigen::VectorXd v(16);
    v << err.e * s[0], err.ed * s[1], ref.q * s[0], ref.qd * s[1], ref.qdd * s[2], 1.0;
    return v;
  }
};

TEST(LewisNnForms, ThePlainLawOverThreeSamplesByHand) {
  const RunConfig cfg = test::scheme_config("lewis_nn");
  const LewisState st;
  LewisByHand want;
  want.r = st.r(cfg.gains);
  want.x = st.x({1.0, 1.0, 1.0});
  expect_lewis_by_hand(cfg, want, st.ref, st.err);
}

TEST(LewisNnForms, TheRobustifyingTermAtAStateWithNonzeroR) {
  const RunConfig cfg = test::scheme_config("lewis_nn");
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
  RunConfig cfg = test::scheme_config("lewis_nn");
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

}  // namespace
}  // namespace rct
