#include "rct/sim/cvode_plant.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "rct/robot/chain_dynamics.hpp"

namespace rct {

struct CvodePlant::Impl {
  explicit Impl(const Chain3& chain) : plant(chain) {}
  ChainDynamics<kJoints> plant;
  JointVec tau = JointVec::Zero();  // held over the current sample
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  void* mem = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  SUNNonlinearSolver nls = nullptr;
  std::string last_message;

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // xdot = (qd, D^{-1}(tau - h - f)). No side effects: CVODE may call it at trial states.
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
    const Impl& self = *static_cast<const Impl*>(user);
    const Eigen::Map<const Eigen::Matrix<double, 2 * kJoints, 1>> x(N_VGetArrayPointer(y));
    Eigen::Map<Eigen::Matrix<double, 2 * kJoints, 1>> xdot(N_VGetArrayPointer(ydot));
    const JointVec q = x.head<kJoints>(), qd = x.tail<kJoints>();
    if (!q.allFinite() || !qd.allFinite()) return -1;
    xdot.head<kJoints>() = qd;
    xdot.tail<kJoints>() = self.plant.forward(q, qd, self.tau);
    return xdot.allFinite() ? 0 : 1;  // recoverable: CVODE retries with a smaller step
  }

  static void on_error(int, const char* module, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_message = std::string(module) + "/" + function + ": " + msg;
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE setup failed in ") + what);
}
template <class T>
T* check_ptr(T* p, const char* what) {
  if (!p) throw std::runtime_error(std::string("CVODE setup failed in ") + what);
  return p;
}
}  // namespace

CvodePlant::CvodePlant(const Chain3& plant, const IntegratorParams& p, const JointVec& q0,
                       const JointVec& qd0, double t0_s)
    : PlantIntegrator(q0, qd0, t0_s),
      impl_(std::make_unique<Impl>(plant)),
      t0_(t0_s),
      params_restart_(p.restart_each_sample),
      reuse_step_(p.reuse_step) {
  if (!is_cvode_method(p.method))
    throw std::invalid_argument("CvodePlant: integrator method is not one of CVODE's");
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
  // Fused vector operations: fewer calls through the N_Vector table per step (N = 6 is tiny).
  check(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  const bool adams = p.method == IntegratorParams::Method::kAdams;
  s.mem = check_ptr(CVodeCreate(adams ? CV_ADAMS : CV_BDF, s.ctx), "CVodeCreate");
  check(CVodeInit(s.mem, Impl::rhs, t0_s, s.y), "CVodeInit");
  check(CVodeSetUserData(s.mem, impl_.get()), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(s.mem, Impl::on_error, impl_.get()), "CVodeSetErrHandlerFn");
  check(CVodeSVtolerances(s.mem, p.rtol, s.abstol), "CVodeSVtolerances");
  check(CVodeSetMaxNumSteps(s.mem, p.max_steps_per_sample), "CVodeSetMaxNumSteps");
  if (adams) {
    s.nls = check_ptr(SUNNonlinSol_FixedPoint(s.y, 0, s.ctx), "SUNNonlinSol_FixedPoint");
    check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver");
  } else {
    s.a = check_ptr(SUNDenseMatrix(2 * kJoints, 2 * kJoints, s.ctx), "SUNDenseMatrix");
    s.ls = check_ptr(SUNLinSol_Dense(s.y, s.a, s.ctx), "SUNLinSol_Dense");
    check(CVodeSetLinearSolver(s.mem, s.ls, s.a), "CVodeSetLinearSolver");
  }
}

CvodePlant::~CvodePlant() = default;

bool CvodePlant::advance(const JointVec& tau, double t_next_s) {
  Impl& s = *impl_;
  s.tau = tau;
  double* y = N_VGetArrayPointer(s.y);
  // The input jumps at t_: restart the multistep history there (or, if asked, keep it).
  const bool restart = params_restart_ && t_ > t0_;
  if (restart) {  // ReInit zeroes CVODE's counters: bank them first
    rhs_evals_base_ = rhs_evals_;
    steps_base_ = steps_;
    if (reuse_step_ && last_step_ > 0) CVodeSetInitStep(s.mem, last_step_);
  }
  if ((restart && CVodeReInit(s.mem, t_, s.y) < 0) || CVodeSetStopTime(s.mem, t_next_s) < 0) {
    error_ = "CVODE restart failed: " + s.last_message;
    return false;
  }
  sunrealtype t_reached = t_;
  const int flag = CVode(s.mem, t_next_s, s.y, &t_reached, CV_NORMAL);
  long nfe = 0, nst = 0;
  CVodeGetNumRhsEvals(s.mem, &nfe);
  CVodeGetNumSteps(s.mem, &nst);
  rhs_evals_ = rhs_evals_base_ + nfe;
  steps_ = steps_base_ + nst;
  CVodeGetLastStep(s.mem, &last_step_);
  if (flag < 0) {
    error_ = "CVODE failed (flag " + std::to_string(flag) + "): " + s.last_message;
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
