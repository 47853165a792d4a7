// What the SUNDIALS-based plants (CVODE, ARKODE ERKStep) share: the context and state vectors,
// the right-hand side x' = (qd, D^{-1}(tau - h - f)) with the held torque, the error handler, and
// the setup checks. Internal to src/rct/sim.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <stdexcept>
#include <string>

#include "rct/robot/arm_dynamics.hpp"
#include "rct/sim/plant_integrator.hpp"
#include "rct/sim/state_vector.hpp"

namespace rct {

/// A solver's user data starts with this: the prepared dynamics and the torque held over the
/// current sample; the vectors hold x = (q, qd) and its absolute tolerances.
struct SundialsPlant {
  SundialsPlant(const ArmDynamics& chain, const IntegratorParams& p, const JointVec& q0,
                const JointVec& qd0, const char* solver_name, StateVector vector);
  ~SundialsPlant();
  SundialsPlant(const SundialsPlant&) = delete;
  SundialsPlant& operator=(const SundialsPlant&) = delete;

  ArmDynamics plant;
  int joints;    ///< the state holds 2 joints doubles
  JointVec tau;  ///< one per joint
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  std::string last_message;  ///< the solver's last error message
  const char* solver;        ///< "CVODE", "ARKODE": for messages

  /// No side effects (a solver may call it at trial states); -1 (unrecoverable) for a non-finite
  /// state, 1 (recoverable: retry with a smaller step) for a non-finite derivative.
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  static void on_error(int code, const char* module, const char* function, char* msg, void* user);

  /// Throws std::runtime_error "<solver> setup failed in <what>" for a negative flag or null.
  void check(int flag, const char* what) const;
  template <class T>
  T* check_ptr(T* p, const char* what) const {
    if (!p) check(-1, what);
    return p;
  }

  /// Copies y into (q, qd); false when a value is not finite.
  bool read_state(JointVec& q, JointVec& qd) const;
  void write_state(const JointVec& q, const JointVec& qd);
};

}  // namespace rct
