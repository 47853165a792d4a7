#include "rct/sim/sundials_plant.hpp"

#include <cmath>
#include <stdexcept>

#include "rct/sim/fixed_nvector.hpp"

namespace rct {

SundialsPlant::SundialsPlant(const ArmDynamics& chain, const IntegratorParams& p,
                             const JointVec& q0, const JointVec& qd0, const char* solver_name,
                             StateVector vector)
    : plant(chain),
      joints(chain.joints()),
      tau(JointVec::Zero(chain.joints())),
      solver(solver_name) {
  check_joint_count(plant, q0, qd0, "the plant's start");
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  // The fixed-size vector wherever SUNDIALS takes any N_Vector (the same bits as the serial one);
  // the caller asks for the serial one where a solver needs it (BDF's dense linear solver).
  if (vector == StateVector::kSerial) {
    y = check_ptr(N_VNew_Serial(2 * joints, ctx), "N_VNew_Serial");
    abstol = check_ptr(N_VNew_Serial(2 * joints, ctx), "N_VNew_Serial");
    // Fused vector operations: fewer calls through the N_Vector table per step.
    check(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial");
  } else {
    y = check_ptr(new_fixed_vector(ctx, 2 * joints), "new_fixed_vector");
    abstol = check_ptr(new_fixed_vector(ctx, 2 * joints), "new_fixed_vector");
  }
  double* yv = N_VGetArrayPointer(y);
  double* at = N_VGetArrayPointer(abstol);
  for (int i = 0; i < joints; ++i) {
    yv[i] = q0[i];
    yv[joints + i] = qd0[i];
    at[i] = p.atol_q_rad;
    at[joints + i] = p.atol_qd_rad_s;
  }
}

SundialsPlant::~SundialsPlant() {
  if (abstol) N_VDestroy(abstol);
  if (y) N_VDestroy(y);
  if (ctx) SUNContext_Free(&ctx);
}

int SundialsPlant::rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const SundialsPlant& self = *static_cast<const SundialsPlant*>(user);
  const int n = self.joints;
  const double* x = N_VGetArrayPointer(y);
  double* xdot = N_VGetArrayPointer(ydot);
  JointVec q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q[i] = x[i];
    qd[i] = x[n + i];
  }
  if (!q.allFinite() || !qd.allFinite()) return -1;
  const JointVec qdd = self.plant.forward(q, qd, self.tau);
  bool finite = true;
  for (int i = 0; i < n; ++i) {
    xdot[i] = qd[i];
    xdot[n + i] = qdd[i];
    finite = finite && std::isfinite(qdd[i]);
  }
  return finite ? 0 : 1;
}

void SundialsPlant::on_error(int, const char* module, const char* function, char* msg, void* user) {
  static_cast<SundialsPlant*>(user)->last_message =
      std::string(module) + "/" + function + ": " + msg;
}

void SundialsPlant::check(int flag, const char* what) const {
  if (flag < 0) throw std::runtime_error(std::string(solver) + " setup failed in " + what);
}

void SundialsPlant::write_state(const JointVec& q, const JointVec& qd) {
  double* yv = N_VGetArrayPointer(y);
  for (int i = 0; i < joints; ++i) {
    yv[i] = q[i];
    yv[joints + i] = qd[i];
  }
}

bool SundialsPlant::read_state(JointVec& q, JointVec& qd) const {
  const double* yv = N_VGetArrayPointer(y);
  for (int i = 0; i < joints; ++i) {
    q[i] = yv[i];
    qd[i] = yv[joints + i];
  }
  return q.allFinite() && qd.allFinite();
}

}  // namespace rct
