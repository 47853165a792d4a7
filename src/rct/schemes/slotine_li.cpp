// Slotine–Li adaptive computed torque (J.-J. E. Slotine & W. Li, "On the adaptive control of robot
// manipulators", Int. J. Robotics Research 6(3), 1987). With e = q_d - q, Lambda = K_P / K_D,
//   qd_r = qd_d + Lambda e,  qdd_r = qdd_d + Lambda edot,  s = edot + Lambda e = qd_r - qd,
//   tau = Y(q, qd, qd_r, qdd_r) theta_hat + Dhat(q) K_D s,
//   theta_hat' = Gamma Y' s,  Gamma = gamma I  (`adaptive.gamma`, tuned),
// over the arm's 14 N parameters (robot/arm_regressor.hpp: links, rotors, friction), starting from
// the nominal model's. K_D s = K_D edot + K_P e is the computed torque's PD term, and Dhat(q) K_D
// is positive definite, so V = s'Ds/2 + (theta - theta_hat)' Gamma^-1 (theta - theta_hat)/2 has V'
// = -s' Dhat K_D s <= 0 (the Ddot - 2C skew property of the Christoffel C). The update is explicit
// Euler at the sample rate. It enters the loop as phi_tau = its torque - the plain computed-torque
// law's.
//
// Two standard strengthenings, both options:
//  - A normalised Gamma (`adaptive.gamma_scaling = "regressor"`): the parameters' units span kg to
//    N m, so gamma I adapts some a million times faster than others in torque terms. Gamma_ii =
//    gamma g / c_i, with c_i the mean square of regressor column i along the reference, equalises
//    each parameter's torque contribution's rate (the diagonal preconditioning of a gradient law;
//    any constant positive-definite Gamma keeps the Lyapunov argument above).
//  - Composite adaptation (J.-J. E. Slotine & W. Li, "Composite adaptive control of robot
//    manipulators", Automatica 25(4), 1989): theta_hat' = Gamma Y' s - rho S W_f' eps (Gamma =
//    gamma S, S the scaling), with the prediction error eps = W_f theta_hat - tau_f of the torque
//    model tau = W(q, qd, qdd) theta: their weighting R = rho / gamma, so that rho sets the
//    prediction term's rate apart from the tuned gamma (its explicit Euler step is stable for T
//    rho lambda_max(S W_f' W_f) < 2 whatever gamma is).
//    Here W is the regressor at the midpoint state of the last sample interval and its measured
//    mean acceleration (the backward difference of qd), tau the torque this law held over that
//    interval, both through the same first-order low-pass. Their own filtered form avoids the
//    acceleration altogether (integrating D qd by parts); this one differentiates the measured
//    velocity, which is fine on the ideal loop and noise under a differenced, quantised one (so
//    experiments/baselines-sensing.toml turns it off). With a servo that delays or saturates the
//    torque the commanded torque is not the applied one; the ideal loop applies it exactly.
#include "rct/schemes/slotine_li.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rct/params/parameter_blocks.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

const char* to_string(GammaScaling g) {
  return g == GammaScaling::kIdentity ? "identity" : "regressor";
}

GammaScaling parse_gamma_scaling(const std::string& s) {
  if (s == "identity") return GammaScaling::kIdentity;
  if (s == "regressor") return GammaScaling::kRegressor;
  throw std::invalid_argument("Gamma scaling '" + s + "' is not one of: identity, regressor");
}

template <int N>
ArmParametersN<N> regressor_normalised_gamma(const ArmRegressorN<N>& regressor,
                                             const PathTask& task, double period_s, double gamma,
                                             int points) {
  ArmParametersN<N> c = ArmParametersN<N>::Zero();
  ArmRegressorMatrixN<N> y;
  for (int i = 0; i < points; ++i) {
    const JointReference r = task.joint(period_s * i / points);
    regressor.evaluate(r.q, r.qd, r.qd, r.qdd, y);
    c += y.colwise().squaredNorm().transpose() / points;
  }
  const double floor = 1e-8 * c.maxCoeff();
  double log_sum = 0;
  int excited = 0;
  for (int i = 0; i < kArmParametersOf<N>; ++i)
    if (c[i] >= floor && c[i] > 0) {
      log_sum += std::log(c[i]);
      ++excited;
    }
  if (excited == 0)
    throw std::invalid_argument(
        "adaptive.gamma_scaling = regressor: the reference excites no "
        "regressor column");
  const double g = std::exp(log_sum / excited);
  ArmParametersN<N> out = ArmParametersN<N>::Zero();
  for (int i = 0; i < kArmParametersOf<N>; ++i)
    if (c[i] >= floor && c[i] > 0) out[i] = gamma * g / c[i];
  return out;
}

namespace {

// The nominal model's chain, of N joints.
template <int N>
SerialChain<N> model_chain(const ComputedTorque& controller) {
  const AnyChain model = controller.model();
  if (const auto* c = std::get_if<SerialChain<N>>(&model)) return *c;
  throw std::invalid_argument("slotine_li: a law for " + std::to_string(N) +
                              " joints on an arm of " + std::to_string(controller.joints()));
}

}  // namespace

template <int N>
SlotineLiAdaptationN<N>::SlotineLiAdaptationN(const ComputedTorque& controller, double gamma)
    : controller_(controller),
      regressor_(model_chain<N>(controller)),
      theta_(arm_parameters(model_chain<N>(controller))),
      gamma_(gamma),
      gamma_scale_(ArmParametersN<N>::Ones()),
      rho_(0.0),
      a_(1.0),
      plain_(rho_ == 0 && (gamma_scale_.array() == 1.0).all()) {}

template <int N>
SlotineLiAdaptationN<N>::SlotineLiAdaptationN(const ComputedTorque& controller, double gamma,
                                              const ArmParametersN<N>& scale,
                                              double composite_weight, double composite_a)
    : controller_(controller),
      regressor_(model_chain<N>(controller)),
      theta_(arm_parameters(model_chain<N>(controller))),
      gamma_(gamma),
      gamma_scale_(scale),
      rho_(composite_weight),
      a_(composite_a),
      plain_(rho_ == 0 && (gamma_scale_.array() == 1.0).all()) {}

template <int N>
void SlotineLiAdaptationN<N>::compensate(const SampleView& v, Compensation& c) {
  const JointVec lambda = v.gains.kp.cwiseQuotient(v.gains.kd);
  const JointVec qd_r = v.ref.qd + lambda.cwiseProduct(v.err.e);
  const JointVec qdd_r = v.ref.qdd + lambda.cwiseProduct(v.err.ed);
  const JointVec s = v.err.ed + lambda.cwiseProduct(v.err.e);
  regressor_.evaluate(v.q, v.qd, qd_r, qdd_r, y_);
  if (plain_) {
    theta_.noalias() +=
        (v.T * gamma_) * (y_.transpose() * VecN<N>(s));  // the 1987 law, Gamma = gamma I
  } else {
    step_.noalias() = (v.T * gamma_) * (y_.transpose() * VecN<N>(s));
    if (rho_ > 0 && samples_ > 0) {
      // The last interval: mean acceleration qdd_d - edd at the midpoint state, and its torque.
      const JointVec q_mid = 0.5 * (q_prev_ + v.q), qd_mid = 0.5 * (qd_prev_ + v.qd);
      const JointVec qdd = v.ref.qdd - v.err.edd;
      regressor_.evaluate(q_mid, qd_mid, qd_mid, qdd, w_);
      if (samples_ == 1) {
        w_f_ = w_;
        tau_f_ = tau_prev_;
      } else {
        w_f_ += a_ * (w_ - w_f_);
        tau_f_ += a_ * (tau_prev_ - tau_f_);
      }
      eps_.noalias() = w_f_ * theta_ - tau_f_;
      step_.noalias() -= (v.T * rho_) * (w_f_.transpose() * eps_);
    }
    theta_ += gamma_scale_.cwiseProduct(step_);
  }
  // The plain law is Dhat u + hhat + fhat with u = qdd_d + K_D s (K_D s = K_D edot + K_P e), so
  // its torque minus ours, Y theta_hat + Dhat K_D s, leaves one inverse-dynamics evaluation:
  // phi_tau = Y theta_hat - (Dhat qdd_d + hhat + fhat).
  c.phi_tau = y_ * theta_ - controller_.dynamics().inverse(v.q, v.qd, v.ref.qdd);
  if (rho_ > 0) {
    tau_prev_ = c.phi_tau + controller_.torque(v.q, v.qd, v.ref, Compensation(v.q.size()));
    q_prev_ = v.q;
    qd_prev_ = v.qd;
    ++samples_;
  }
}

#define RCT_SLOTINE_LI_FOR(N)                                                                     \
  template ArmParametersN<N> regressor_normalised_gamma(const ArmRegressorN<N>&, const PathTask&, \
                                                        double, double, int);                     \
  template class SlotineLiAdaptationN<N>;
RCT_SLOTINE_LI_FOR(2)
RCT_SLOTINE_LI_FOR(3)
RCT_SLOTINE_LI_FOR(4)
RCT_SLOTINE_LI_FOR(5)
RCT_SLOTINE_LI_FOR(6)
RCT_SLOTINE_LI_FOR(7)
#undef RCT_SLOTINE_LI_FOR

namespace {

template <int N>
std::unique_ptr<Compensator> make_adaptation(const SchemeContext& ctx,
                                             const SerialChain<N>& model) {
  const AdaptiveParams& p = ctx.parameters.get<AdaptiveParams>();
  const ComputedTorque& controller = ctx.controller;
  if (p.gamma_scaling == GammaScaling::kIdentity && p.composite_weight == 0)
    return std::make_unique<SlotineLiAdaptationN<N>>(controller, p.gamma);
  ArmParametersN<N> scale = ArmParametersN<N>::Ones();
  if (p.gamma_scaling == GammaScaling::kRegressor)
    scale = regressor_normalised_gamma(ArmRegressorN<N>(model), PathTask(model, ctx.task),
                                       ctx.task.period_s, 1.0);
  const double a = 1.0 - std::exp(-2.0 * M_PI * p.composite_cutoff_hz * ctx.sample_time_s);
  return std::make_unique<SlotineLiAdaptationN<N>>(controller, p.gamma, scale, p.composite_weight,
                                                   a);
}

struct SlotineLi : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    return std::visit([&ctx](const auto& model) { return make_adaptation(ctx, model); },
                      ctx.controller.model());
  }
  std::optional<LearningGain> learning_gain() const override {
    return LearningGain{"adaptive.gamma", "γ", -1.0, 5.0};
  }
};

std::vector<ParameterRow<AdaptiveParams>> adaptive_rows() {
  using P = AdaptiveParams;
  return {
      number_row<P>("adaptive.gamma",
                    "slotine_li scheme: adaptation gain gamma (Gamma = gamma I, or scaled)",
                    RCT_FIELD(gamma), non_negative()),
      choice_row<P>("adaptive.gamma_scaling",
                    "slotine_li scheme: identity (Gamma = gamma I) or regressor (per-parameter, "
                    "from the regressor's column norms on the reference)",
                    RCT_FIELD(gamma_scaling), parse_gamma_scaling, {"identity", "regressor"}),
      number_row<P>("adaptive.composite_weight",
                    "slotine_li scheme: weight rho of the torque prediction error (composite "
                    "adaptation, 1989); 0: off",
                    RCT_FIELD(composite_weight), non_negative()),
      number_row<P>("adaptive.composite_cutoff_hz",
                    "slotine_li scheme: low-pass cutoff of the composite law's torque and "
                    "regressor [Hz]",
                    RCT_FIELD(composite_cutoff_hz), positive()),
  };
}

}  // namespace
RCT_REGISTER_PARAMETERS(AdaptiveParams, "adaptive", 20, adaptive_rows(), "slotine_li");
RCT_REGISTER_SCHEME(
    SlotineLi, "slotine_li",
    "Slotine-Li adaptive computed torque over the arm's 14 N parameters (gamma; composite option)");
}  // namespace rct
