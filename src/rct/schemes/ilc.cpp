// Iterative learning control on the repeated circle (Arimoto, Kawamura & Miyazaki 1984, "Bettering
// operation of robots by learning"; the Q-filtered form of Bristow, Tharayil & Alleyne 2006, "A
// survey of iterative learning control", IEEE Control Systems 26(3)). The circle repeats every N
// samples; cycle j + 1 adds to the reference acceleration what cycle j learnt:
//   phi_a^{j+1}(i) = Q[ phi_a^j(i) + gamma L(e^j(i + l)) ],
//   L(e) = K_P e (P-type),  K_P e + K_D edot (PD-type)  or  edd + K_D edot + K_P e (model),
// with l the lead (the compensation of sample i shows in the error from sample i + 1 on) and Q a
// zero-phase low-pass (a first-order filter run forward and then backward over the cycle; wrapped
// around it with `ilc.q_wrap`, ilc_q_filter.hpp). The model-based type is plant-inversion ILC
// (Bristow et al., section "Plant inversion methods"): under computed torque with a perfect model
// the error obeys edd + K_D edot + K_P e = -phi_a + d, d the model error in acceleration terms, so
// in continuous time L = edd + K_D edot + K_P e at gamma = 1 would cancel last cycle's d in one
// step (the nominal closed loop inverted; the same signal v that RCT trains on). Sampled, edd is
// the backward difference of the measured velocity, the mean over the interval the last
// compensation acted on, paired with e and edot at its end: a residual of order K_D T per cycle,
// and with the model error (D^-1 Dhat != I) the contraction is 1 - gamma D^-1 Dhat, not 0. With
// computed torque the loop from phi_a to K_D edot + K_P e is P(s) = (K_D s + K_P) /
// (s^2 + K_D s + K_P), whose real part is positive at every frequency when K_D^2 > K_P (both gain
// sets of the paper): the update contracts for a small enough gamma (`ilc.gain`, tuned). Storage:
// the cycle being applied and the one being learnt, allocated before the loop. The lead is at
// least one sample.
#include "rct/schemes/ilc.hpp"

#include <cmath>
#include <stdexcept>

#include "rct/control/compensator.hpp"
#include "rct/params/parameter_blocks.hpp"
#include "rct/schemes/ilc_q_filter.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

const char* to_string(IlcType t) {
  switch (t) {
    case IlcType::kP:
      return "p";
    case IlcType::kPD:
      return "pd";
    case IlcType::kModel:
      return "model";
  }
  return "?";
}

IlcType parse_ilc_type(const std::string& s) {
  if (s == "p") return IlcType::kP;
  if (s == "pd") return IlcType::kPD;
  if (s == "model") return IlcType::kModel;
  throw std::invalid_argument("ILC type '" + s + "' is not one of: p, pd, model");
}

namespace {

class IterativeLearning final : public Compensator {
 public:
  IterativeLearning(const IlcParams& p, int joints, long samples_per_cycle, double T)
      : p_(p),
        n_(samples_per_cycle),
        a_(1.0 - std::exp(-2.0 * M_PI * p.q_cutoff_hz * T)),
        applied_(joints, samples_per_cycle),
        next_(joints, samples_per_cycle) {
    applied_.setZero();
    next_.setZero();
  }

  // The error at sample k is the response to the compensation of sample k - lead: it updates that
  // sample of the next cycle. The first sample of a cycle closes the previous one; the errors of
  // the previous cycle's last lead - 1 samples arrive after that and are not used.
  void learn(const SampleView& s) override {
    const long m = s.k % n_, l = p_.lead_samples;
    if (s.k >= l && (m == 0 || m >= l)) {
      const long i = (s.k - l) % n_;
      JointVec err = s.gains.kp.cwiseProduct(s.err.e);
      if (p_.type != IlcType::kP) err += s.gains.kd.cwiseProduct(s.err.ed);
      if (p_.type == IlcType::kModel) err += s.err.edd;
      next_.col(i) = applied_.col(i) + p_.gain * err;
    }
    if (m == 0) finish_cycle();
  }

  void compensate(const SampleView& s, Compensation& c) override {
    c.phi_a = applied_.col(s.k % n_);
  }

 private:
  // The Q-filter over the learnt cycle (forward, then backward: no phase lag), then it is applied.
  // Samples of the cycle whose error arrives only in the next one (the lead) keep last cycle's.
  void finish_cycle() {
    for (long i = n_ - p_.lead_samples + 1; i < n_; ++i) next_.col(i) = applied_.col(i);
    zero_phase_lowpass(next_, a_, p_.q_wrap);
    applied_.swap(next_);
  }

  IlcParams p_;
  long n_;
  double a_;
  Eigen::MatrixXd applied_, next_;  // joints x N: phi_a of every sample of the cycle
};

struct Ilc : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    const IlcParams& p = ctx.parameters.get<IlcParams>();
    const long n = std::lround(ctx.task.period_s / ctx.sample_time_s);
    if (p.lead_samples >= n)
      throw std::invalid_argument("ilc.lead_samples must be below the samples of one cycle");
    return std::make_unique<IterativeLearning>(p, ctx.controller.joints(), n, ctx.sample_time_s);
  }
  std::optional<LearningGain> learning_gain() const override {
    return LearningGain{"ilc.gain", "γ", -3.0, 0.5};
  }
};

std::vector<ParameterRow<IlcParams>> ilc_rows() {
  using P = IlcParams;
  return {
      number_row<P>("ilc.gain", "ilc scheme: learning gain gamma", RCT_FIELD(gain), non_negative()),
      choice_row<P>("ilc.type",
                    "ilc scheme: p (gamma K_P e), pd (gamma (K_P e + K_D edot)) or model (gamma "
                    "(edd + K_D edot + K_P e): the nominal closed loop inverted)",
                    RCT_FIELD(type), parse_ilc_type, {"p", "pd", "model"}),
      number_row<P>("ilc.q_cutoff_hz", "ilc scheme: zero-phase Q-filter cutoff [Hz]",
                    RCT_FIELD(q_cutoff_hz), positive()),
      bool_row<P>("ilc.q_wrap",
                  "ilc scheme: the Q-filter treats the cycle as one period of a periodic signal",
                  RCT_FIELD(q_wrap)),
      integer_row<P>("ilc.lead_samples",
                     "ilc scheme: the update uses the error this many samples later",
                     RCT_FIELD(lead_samples), at_least(1)),
  };
}

}  // namespace
RCT_REGISTER_PARAMETERS(IlcParams, "ilc", 40, ilc_rows(), "ilc");
RCT_REGISTER_SCHEME(
    Ilc, "ilc",
    "iterative learning control: phi_a from the last cycle's error (P/PD/model-based, Q-filter)");
}  // namespace rct
