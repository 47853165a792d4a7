// A compensator written in Python, run by the C++ loop: the loop's Compensator contract forwarded
// to the object's learn(sample) and compensate(sample) methods, with the GIL held (the run that
// uses one runs on the thread that holds it).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "rct/config/run_config.hpp"
#include "rct/control/compensator.hpp"
#include "rct/sim/closed_loop.hpp"

namespace rct::python {

/// What a Python compensator sees at one sample (copies: the object may keep them).
struct Sample {
  long k = 0;
  double t = 0.0, T = 0.0;
  double period = 0.0;                  ///< the path's period P [s]
  long k_cycle = 0;                     ///< the sample's index within its cycle, 0 .. P/T - 1
  JointVec q_des, qdot_des, qddot_des;  ///< the reference
  JointVec q, qdot;                     ///< the measured state
  JointVec e, edot, eddot;              ///< the tracking error of the measurements
  JointVec kp, kd;                      ///< the gains
  /// The nominal model at the measured state: tau = D_hat u + h_hat + f_hat + phi_tau is the law.
  JointMat D_hat;
  JointVec h_hat, f_hat;
  JointVec tau_applied;  ///< the torque applied over the previous sample (zeros at k = 0)
  bool reset = false;    ///< compensate's sample just after the arm was put back at its start
};

/// Wraps a Python object with learn(sample) and compensate(sample) -> Compensation (or None).
class PyCompensator final : public Compensator {
 public:
  /// `period_s`: the path's period, which each Sample carries; `timing` (the samples of a cycle,
  /// the resets) and `nominal` (the controller's model) are the run's, which outlives the
  /// compensator.
  PyCompensator(pybind11::object obj, double period_s, const LoopTiming& timing,
                const ArmDynamics& nominal)
      : obj_(std::move(obj)),
        period_(period_s),
        timing_(timing),
        nominal_(nominal),
        tau_applied_(JointVec::Zero(nominal.joints())),
        outputs_(Eigen::VectorXd::Zero(4 * nominal.joints())) {}
  void learn(const SampleView& s) override;
  void compensate(const SampleView& s, Compensation& c) override;
  /// The last compensation, phi_a, phi_d, phi_q, phi_tau one after another (time series columns).
  const Eigen::VectorXd* recorded() const override { return &outputs_; }
  /// The torque the actuator applied over the sample just computed (the loop reports it to its
  /// observer, after compensate): the next Sample's tau_applied.
  void applied(const JointVec& tau) { tau_applied_ = tau; }

  /// The first output that was not finite ("Compensation.phi_a, joint 1, was nan at sample 12,
  /// t = 0.012 s"), empty if none: it makes the torque non-finite, so the loop ends the run there
  /// as diverged, and this names the cause in its message.
  const std::string& non_finite() const { return non_finite_; }

 private:
  Sample sample_of(const SampleView& s) const;
  pybind11::object obj_;
  double period_;
  const LoopTiming& timing_;
  const ArmDynamics& nominal_;
  JointVec tau_applied_;
  Eigen::VectorXd outputs_;
  long calls_ = 0;
  std::string non_finite_;
};

/// The names of recorded()'s values as time series columns: phi_a_1 ... phi_tau_N.
std::vector<std::string> compensation_columns(int joints);

/// cfg's run with `compensator` (a Python object) in place of its scheme's, on this thread with the
/// GIL held; a non-finite output ends it as diverged, its message naming the output.
RunResult run_python(const RunConfig& cfg, const pybind11::object& compensator,
                     SampleObserver* observer);

/// A Python value as a joint vector: `joints` numbers (0: any count an arm may have, 2 to 7),
/// finite unless `finite_only` is false, or a ValueError naming `what`.
JointVec joint_vector(const pybind11::handle& v, const std::string& what, int joints,
                      bool finite_only = true);

}  // namespace rct::python
