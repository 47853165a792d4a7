#include "rct/sim/fixed_step_plant.hpp"

#include <stdexcept>

namespace rct {

FixedStepPlant::FixedStepPlant(const ArmDynamics& plant, const IntegratorParams& params,
                               const JointVec& q0, const JointVec& qd0, double t0_s)
    : PlantIntegrator(q0, qd0, t0_s),
      plant_(plant),
      rk4_(params.method == IntegratorParams::Method::kRk4),
      substeps_(params.substeps) {
  if (is_adaptive_method(params.method))
    throw std::invalid_argument("FixedStepPlant: integrator method is an adaptive one");
  if (substeps_ < 1) throw std::invalid_argument("integrator.substeps must be at least 1");
}

void FixedStepPlant::set_plant(const ArmDynamics& plant) { plant_ = plant; }

void FixedStepPlant::reset_state(const JointVec& q, const JointVec& qd) {
  q_ = q;
  qd_ = qd;
}

bool FixedStepPlant::advance(const JointVec& tau, double t_next_s) {
  const double h = (t_next_s - t_) / substeps_;
  // qdd of the state (q, qd); counted as one right-hand side.
  const auto acc = [&](const JointVec& q, const JointVec& qd) {
    ++rhs_evals_;
    return JointVec(plant_.forward(q, qd, tau));
  };
  JointVec q = q_, qd = qd_;
  for (int i = 0; i < substeps_; ++i) {
    if (rk4_) {
      const JointVec a1 = acc(q, qd);
      const JointVec q2 = q + 0.5 * h * qd, qd2 = qd + 0.5 * h * a1;
      const JointVec a2 = acc(q2, qd2);
      const JointVec q3 = q + 0.5 * h * qd2, qd3 = qd + 0.5 * h * a2;
      const JointVec a3 = acc(q3, qd3);
      const JointVec q4 = q + h * qd3, qd4 = qd + h * a3;
      const JointVec a4 = acc(q4, qd4);
      q += (h / 6.0) * (qd + 2.0 * qd2 + 2.0 * qd3 + qd4);
      qd += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    } else {
      const JointVec a = acc(q, qd);
      q += h * qd;
      qd += h * a;
    }
    ++steps_;
    if (!q.allFinite() || !qd.allFinite()) {
      error_ = "non-finite state in a fixed step";
      return false;
    }
  }
  q_ = q;
  qd_ = qd;
  t_ = t_next_s;
  return true;
}

}  // namespace rct
