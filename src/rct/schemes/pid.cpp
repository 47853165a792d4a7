// PID computed torque: computed torque with integral action on the measured position error,
//   u = qdd_d + K_D (qd_d - qd) + K_P (q_d - q) + K_I z,   z_k = clamp(z_{k-1} + T e_k, +-z_max),
// the textbook remedy for a constant or slowly varying model error (e.g. Craig, "Introduction to
// Robotics", ch. 10: the PID law with computed torque). The integral enters as the reference
// acceleration term phi_a = K_I z; the clamp on z is the anti-windup. No network, no training
// signal: K_I (`pid.ki`) is its gain, z_max (`pid.integral_limit_rad_s`) the clamp.
#include "rct/schemes/pid.hpp"

#include <algorithm>

#include "rct/control/compensator.hpp"
#include "rct/params/parameter_blocks.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {
namespace {

class IntegralAction final : public Compensator {
 public:
  IntegralAction(const JointVec& ki, double limit)
      : ki_(ki), limit_(limit), z_(JointVec::Zero(ki.size())) {}

  // The integral advances with every sample's error, the first one included (learn() starts at
  // k = 1, so compensate() takes the k = 0 error itself).
  void learn(const SampleView&) override {}
  void compensate(const SampleView& s, Compensation& c) override {
    for (Eigen::Index i = 0; i < z_.size(); ++i)
      z_[i] = std::clamp(z_[i] + s.T * s.err.e[i], -limit_, limit_);
    c.phi_a = ki_.cwiseProduct(z_);
  }

 private:
  JointVec ki_;
  double limit_;
  JointVec z_;
};

struct Pid : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext& ctx) const override {
    const PidParams& p = ctx.parameters.get<PidParams>();
    const Gains& g = ctx.controller.gains();
    return std::make_unique<IntegralAction>(
        p.ki.value_or(JointVec(kPidKiBoundFraction * g.kd.cwiseProduct(g.kp))),
        p.integral_limit_rad_s);
  }
  // K_I from 1 to 10^4.5: the error dynamics e''' + K_D e'' + K_P e' + K_I e = 0 are stable only
  // for K_I < K_D K_P (31250 at the paper's high gains, 250 at its low ones); the tuner finds the
  // edge and scores the diverging side.
  std::optional<LearningGain> learning_gain() const override {
    return LearningGain{"pid.ki", "K_I", 0.0, 4.5};
  }
};

// pid.ki: numbers as any three-vector key, or "auto" (its default): a fraction of the bound.
ParameterRow<PidParams> ki_row() {
  using P = PidParams;
  const Domain d = non_negative();
  ParameterRow<P> r = make_row<P>(
      "pid.ki",
      "pid scheme: integral gain K_I, all joints (or ki1,ki2,ki3) [1/s^3]; auto: a quarter of "
      "each joint's stability bound K_D K_P",
      [](P& p, const std::string& v) {
        if (trim(v) == "auto") {
          p.ki.reset();
          return;
        }
        JointVec k;
        try {
          assign_triple(k, parse_triple(v));
        } catch (const std::invalid_argument&) {
          throw std::invalid_argument("'" + trim(v) + "': expected auto, or 1 or 3 numbers >= 0");
        }
        p.ki = k;
      },
      [](const P& p) { return p.ki ? triple_text(*p.ki, true) : std::string("auto"); },
      [d](const P& p) { return p.ki ? row_detail::check_all(*p.ki, d) : std::string(); }, d);
  r.width = 3;
  return r;
}

std::vector<ParameterRow<PidParams>> pid_rows() {
  using P = PidParams;
  return {
      ki_row(),
      number_row<P>("pid.integral_limit_rad_s",
                    "pid scheme: anti-windup clamp on each integral of e [rad s]",
                    RCT_FIELD(integral_limit_rad_s), positive()),
  };
}

}  // namespace
RCT_REGISTER_PARAMETERS(PidParams, "pid", 10, pid_rows(), "pid");
RCT_REGISTER_SCHEME(Pid, "pid", "computed torque with integral action on e (K_I, anti-windup)");
}  // namespace rct
