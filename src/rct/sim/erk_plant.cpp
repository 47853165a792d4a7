#include "rct/sim/erk_plant.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <stdexcept>

#include "rct/robot/chain_dynamics.hpp"

namespace rct {

struct ErkPlant::Impl {
  explicit Impl(const Chain3& chain) : plant(chain) {}
  ChainDynamics<kJoints> plant;
  JointVec tau = JointVec::Zero();  // held over the current sample
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  std::string last_message;

  ~Impl() {
    if (mem) ERKStepFree(&mem);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // xdot = (qd, D^{-1}(tau - h - f)), as CvodePlant's.
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
    const Impl& self = *static_cast<const Impl*>(user);
    const Eigen::Map<const Eigen::Matrix<double, 2 * kJoints, 1>> x(N_VGetArrayPointer(y));
    Eigen::Map<Eigen::Matrix<double, 2 * kJoints, 1>> xdot(N_VGetArrayPointer(ydot));
    const JointVec q = x.head<kJoints>(), qd = x.tail<kJoints>();
    if (!q.allFinite() || !qd.allFinite()) return -1;
    xdot.head<kJoints>() = qd;
    xdot.tail<kJoints>() = self.plant.forward(q, qd, self.tau);
    return xdot.allFinite() ? 0 : 1;
  }

  static void on_error(int, const char* module, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_message = std::string(module) + "/" + function + ": " + msg;
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("ARKODE setup failed in ") + what);
}
template <class T>
T* check_ptr(T* p, const char* what) {
  if (!p) throw std::runtime_error(std::string("ARKODE setup failed in ") + what);
  return p;
}
}  // namespace

ErkPlant::ErkPlant(const Chain3& plant, const IntegratorParams& p, const JointVec& q0,
                   const JointVec& qd0, double t0_s)
    : PlantIntegrator(q0, qd0, t0_s),
      impl_(std::make_unique<Impl>(plant)),
      t0_(t0_s),
      reset_each_sample_(p.restart_each_sample) {
  ARKODE_ERKTableID table;
  if (p.method == IntegratorParams::Method::kDormandPrince)
    table = ARKODE_DORMAND_PRINCE_7_4_5;
  else if (p.method == IntegratorParams::Method::kVerner)
    table = ARKODE_VERNER_8_5_6;
  else
    throw std::invalid_argument("ErkPlant: integrator method is not an ERK one");
  Impl& s = *impl_;
  check(SUNContext_Create(nullptr, &s.ctx), "SUNContext_Create");
  s.y = check_ptr(N_VNew_Serial(2 * kJoints, s.ctx), "N_VNew_Serial");
  s.abstol = check_ptr(N_VNew_Serial(2 * kJoints, s.ctx), "N_VNew_Serial");
  double* y = N_VGetArrayPointer(s.y);
  double* at = N_VGetArrayPointer(s.abstol);
  for (int i = 0; i < kJoints; ++i) {
    y[i] = q0[i];
    y[kJoints + i] = qd0[i];
    at[i] = p.atol_q_rad;
    at[kJoints + i] = p.atol_qd_rad_s;
  }
  check(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  s.mem = check_ptr(ERKStepCreate(Impl::rhs, t0_s, s.y, s.ctx), "ERKStepCreate");
  check(ERKStepSetUserData(s.mem, impl_.get()), "ERKStepSetUserData");
  check(ERKStepSetErrHandlerFn(s.mem, Impl::on_error, impl_.get()), "ERKStepSetErrHandlerFn");
  check(ERKStepSVtolerances(s.mem, p.rtol, s.abstol), "ERKStepSVtolerances");
  check(ERKStepSetMaxNumSteps(s.mem, p.max_steps_per_sample), "ERKStepSetMaxNumSteps");
  check(ERKStepSetTableNum(s.mem, table), "ERKStepSetTableNum");
}

ErkPlant::~ErkPlant() = default;

bool ErkPlant::advance(const JointVec& tau, double t_next_s) {
  Impl& s = *impl_;
  s.tau = tau;
  double* y = N_VGetArrayPointer(s.y);
  // The held torque jumps at t_: drop the derivative kept from the last stage, keep the step.
  if (reset_each_sample_ && t_ > t0_) {
    if (last_step_ > 0) ERKStepSetInitStep(s.mem, last_step_);
    long nfe_before = 0, nst_before = 0, nfe_after = 0, nst_after = 0;
    ERKStepGetNumRhsEvals(s.mem, &nfe_before);
    ERKStepGetNumSteps(s.mem, &nst_before);
    if (ERKStepReset(s.mem, t_, s.y) < 0) {
      error_ = "ERKStep reset failed: " + s.last_message;
      return false;
    }
    // Bank what a reset zeroed, so the totals stay sums over the whole run.
    ERKStepGetNumRhsEvals(s.mem, &nfe_after);
    ERKStepGetNumSteps(s.mem, &nst_after);
    if (nfe_after < nfe_before) rhs_evals_base_ += nfe_before - nfe_after;
    if (nst_after < nst_before) steps_base_ += nst_before - nst_after;
  }
  if (ERKStepSetStopTime(s.mem, t_next_s) < 0) {
    error_ = "ERKStep stop time failed: " + s.last_message;
    return false;
  }
  sunrealtype t_reached = t_;
  const int flag = ERKStepEvolve(s.mem, t_next_s, s.y, &t_reached, ARK_NORMAL);
  long nfe = 0, nst = 0;
  ERKStepGetNumRhsEvals(s.mem, &nfe);
  ERKStepGetNumSteps(s.mem, &nst);
  rhs_evals_ = rhs_evals_base_ + nfe;
  steps_ = steps_base_ + nst;
  ERKStepGetLastStep(s.mem, &last_step_);
  if (flag < 0) {
    error_ = "ERKStep failed (flag " + std::to_string(flag) + "): " + s.last_message;
    return false;
  }
  for (int i = 0; i < kJoints; ++i) {
    q_[i] = y[i];
    qd_[i] = y[kJoints + i];
  }
  t_ = t_next_s;
  return q_.allFinite() && qd_.allFinite();
}

}  // namespace rct
