// PID computed torque: computed torque with integral action on the measured position error,
//   u = qdd_d + K_D (qd_d - qd) + K_P (q_d - q) + K_I z,   z_k = clamp(z_{k-1} + T e_k, +-z_max),
// the textbook remedy for a constant or slowly varying model error (e.g. Craig, "Introduction to
// Robotics", ch. 10: the PID law with computed torque). The integral enters as the reference
// acceleration term phi_a = K_I z; the clamp on z is the anti-windup. No network, no training
// signal: K_I (`pid.ki`) is its gain, z_max (`pid.integral_limit_rad_s`) the clamp.
#include "rct/schemes/pid.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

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
    const Eigen::Index n = ctx.controller.joints();
    JointVec ki = p.ki.value_or(JointVec(kPidKiBoundFraction * g.kd.cwiseProduct(g.kp)));
    if (ki.size() == 1) ki = JointVec::Constant(n, ki[0]);  // one number: every joint
    if (ki.size() != n)
      throw std::invalid_argument("pid.ki: " + std::to_string(ki.size()) +
                                  " numbers for an arm of " + std::to_string(n) +
                                  " joints (one number sets every joint)");
    return std::make_unique<IntegralAction>(ki, p.integral_limit_rad_s);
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
      "pid scheme: integral gain K_I, all joints (or one per joint: ki1,ki2,...) [1/s^3]; auto: a "
      "quarter of "
      "each joint's stability bound K_D K_P",
      [](P& p, const std::string& v) {
        if (trim(v) == "auto") {
          p.ki.reset();
          return;
        }
        try {
          p.ki = parse_joint_values(v, 0);  // one number stays one: the arm's count is not known
        } catch (const std::invalid_argument&) {
          throw std::invalid_argument("'" + trim(v) +
                                      "': expected auto, or 1 number or one per joint, >= 0");
        }
      },
      [](const P& p) { return p.ki ? joint_text(*p.ki, true) : std::string("auto"); },
      [d](const P& p) { return p.ki ? row_detail::check_all(*p.ki, d) : std::string(); }, d);
  r.width = 3;
  r.per_joint = true;
  // One number stays one (the block does not know the arm); a list equal on every joint becomes
  // one number when the robot changes, and another list must have the arm's count.
  r.fit = [](P& p, int) {
    if (p.ki && p.ki->size() > 1 && (p.ki->array() == (*p.ki)[0]).all())
      p.ki = JointVec::Constant(1, (*p.ki)[0]);
  };
  r.joint_check = [](const P& p, int n) {
    if (!p.ki || p.ki->size() == 1 || p.ki->size() == n) return std::string();
    return std::to_string(p.ki->size()) + " numbers for an arm of " + std::to_string(n) +
           " joints (one number sets every joint)";
  };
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
