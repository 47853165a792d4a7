// The neural adaptive controller with guaranteed tracking of F. L. Lewis, A. Yesildirek & K. Liu,
// "Multilayer neural-net robot controller with guaranteed tracking performance", IEEE Trans.
// Neural Networks 7(2), 1996. A two-layer network f_hat = W' sigma(V' x) with sigmoid hidden
// units (and a bias unit) on x = (e, edot, q_d, qd_d, qdd_d, 1) adds its torque to the plain
// computed-torque law, phi_tau = f_hat, and learns from the filtered error r = edot + Lambda e,
// Lambda = K_P / K_D, by their Lyapunov-derived tuning law with e-modification (their Theorem 3.1):
//   W'  = F sigma r' - F sigma_prime V' x r' - kappa F |r| W,
//   V'  = G x (sigma_prime' W r)' - kappa G |r| V,
// F = gain I (`lewis.gain`, tuned), G = g_ratio F (their examples take F = G), kappa
// (`lewis.kappa`). Their control law adds the robustifying term -v = K_Z (|Z_hat|_F + Z_B) r,
// Z_hat = diag(W_hat, V_hat), without which their Theorem 3.1 does not hold: phi_tau = f_hat +
// K_Z (|Z_hat|_F + Z_B) r (`lewis.kz`, `lewis.zb`; K_Z = 0 leaves it out). The computed torque's PD
// term is Dhat(q) K_D r, their K_v r with K_v = Dhat K_D; their proof assumes their own law, so
// with the nominal model in front this is their update used as a compensator, as the paper's
// networks are. Their inputs are raw; `lewis.scale_inputs` scales them as the paper's networks'
// (e with q_d, edot with qd_d), so that the sigmoids are not saturated by q_d of a few radians. W
// starts at zero (their choice), V uniform in +-init_scale; Euler steps at the sample rate.
#include "rct/schemes/lewis_nn.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "rct/control/compensator.hpp"
#include "rct/params/parameter_blocks.hpp"
#include "rct/random/random_stream.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {
namespace {

class LewisNetwork final : public Compensator {
 public:
  // 5 joints + 1 inputs: e, edot, q_d, qd_d, qdd_d (one per joint each) and the bias input.
  LewisNetwork(const LewisParams& p, const std::array<double, 3>& scale, int joints)
      : p_(p),
        scale_(p.scale_inputs ? scale : std::array<double, 3>{1.0, 1.0, 1.0}),
        v_(5 * joints + 1, p.hidden),
        w_(p.hidden + 1, joints),
        x_(5 * joints + 1),
        z_(p.hidden),
        sigma_(p.hidden + 1),
        slope_(p.hidden),
        a_(p.hidden + 1),
        b_(p.hidden) {
    RandomStream draws(p.seed);
    for (Eigen::Index i = 0; i < v_.size(); ++i) v_.data()[i] = draws.symmetric(p.init_scale);
    w_.setZero();
  }

  void learn(const SampleView&) override {}

  void compensate(const SampleView& s, Compensation& c) override {
    const JointVec lambda = s.gains.kp.cwiseQuotient(s.gains.kd);
    const JointVec r = s.err.ed + lambda.cwiseProduct(s.err.e);
    x_ << s.err.e * scale_[0], s.err.ed * scale_[1], s.ref.q * scale_[0], s.ref.qd * scale_[1],
        s.ref.qdd * scale_[2], 1.0;
    z_.noalias() = v_.transpose() * x_;
    const Eigen::Index n = z_.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      sigma_[i] = 1.0 / (1.0 + std::exp(-z_[i]));
      slope_[i] = sigma_[i] * (1.0 - sigma_[i]);
    }
    sigma_[n] = 1.0;
    c.phi_tau.noalias() = w_.transpose() * sigma_;
    if (p_.kz > 0)
      c.phi_tau += (p_.kz * (std::sqrt(w_.squaredNorm() + v_.squaredNorm()) + p_.zb)) * r;

    // The tuning law, from this sample's values (b uses W before its update).
    const double rn = r.norm(), gain = s.T * p_.gain, gain_v = gain * p_.g_ratio;
    // Against a fixed-size three-vector for three joints: the product sums a row's tail in another
    // order for a run-time size, and the built-in arm's runs keep their bits.
    if (r.size() == 3)
      b_.noalias() = w_.topRows(n) * Vec3(r);
    else
      b_.noalias() = w_.topRows(n) * r;
    b_.array() *= slope_.array();
    a_ = sigma_;
    a_.head(n).array() -= slope_.array() * z_.array();
    w_ *= 1.0 - gain * p_.kappa * rn;
    a_ *= gain;  // scaled in place: the outer product with r of a run-time size would evaluate
                 // gain a into a temporary of its own (an allocation per sample)
    w_.noalias() += a_ * r.transpose();
    v_ *= 1.0 - gain_v * p_.kappa * rn;
    v_.noalias() += gain_v * x_ * b_.transpose();
  }

 private:
  LewisParams p_;
  std::array<double, 3> scale_;  // of positions, velocities, accelerations among the inputs
  Eigen::MatrixXd v_, w_;        // first layer (inputs x hidden), second (hidden + bias x joints)
  Eigen::VectorXd x_;
  Eigen::VectorXd z_, sigma_, slope_, a_, b_;
};

struct LewisNn : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    return std::make_unique<LewisNetwork>(ctx.parameters.get<LewisParams>(),
                                          ctx.network.input_scale, ctx.controller.joints());
  }
  std::optional<LearningGain> learning_gain() const override {
    return LearningGain{"lewis.gain", "F", -1.0, 5.0};
  }
  bool random_start() const override { return true; }  // V's initial weights (lewis.seed)
  // With lewis.scale_inputs, the paper's networks' input scales.
  std::vector<std::string> reads_keys() const override {
    return {"network.input_scale", "network.input_gain"};
  }
};

std::vector<ParameterRow<LewisParams>> lewis_rows() {
  using P = LewisParams;
  return {
      integer_row<P>("lewis.hidden", "lewis_nn scheme: hidden sigmoid neurons", RCT_FIELD(hidden),
                     at_least(1)),
      number_row<P>("lewis.gain", "lewis_nn scheme: second layer's update gain F = gain I",
                    RCT_FIELD(gain), non_negative()),
      number_row<P>("lewis.g_ratio",
                    "lewis_nn scheme: first layer's update gain G = g_ratio F (1: F = G)",
                    RCT_FIELD(g_ratio), non_negative()),
      number_row<P>("lewis.kappa", "lewis_nn scheme: e-modification gain kappa", RCT_FIELD(kappa),
                    non_negative()),
      number_row<P>(
          "lewis.kz",
          "lewis_nn scheme: robustifying gain K_Z of -K_Z (|Z|_F + Z_B) r [N m s/rad]; 0: off",
          RCT_FIELD(kz), non_negative()),
      number_row<P>("lewis.zb", "lewis_nn scheme: bound Z_B on the ideal weights' norm",
                    RCT_FIELD(zb), non_negative()),
      bool_row<P>("lewis.scale_inputs",
                  "lewis_nn scheme: inputs scaled as the paper's networks' (network.input_scale)",
                  RCT_FIELD(scale_inputs)),
      number_row<P>("lewis.init_scale",
                    "lewis_nn scheme: first-layer weights uniform in +-init_scale",
                    RCT_FIELD(init_scale), non_negative()),
      integer_row<P>("lewis.seed", "lewis_nn scheme: seed of the first layer's weights",
                     RCT_FIELD(seed), non_negative())
          .seeds(SeedRole::kRun),
  };
}

}  // namespace
RCT_REGISTER_PARAMETERS(LewisParams, "lewis", 30, lewis_rows(), "lewis_nn");
RCT_REGISTER_SCHEME(
    LewisNn, "lewis_nn",
    "Lewis-Yesildirek-Liu two-layer NN in the torque loop, e-modification (F, G, K_Z)");
}  // namespace rct
