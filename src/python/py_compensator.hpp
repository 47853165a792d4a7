// A compensator written in Python, run by the C++ loop: the loop's Compensator contract forwarded
// to the object's learn(sample) and compensate(sample) methods, with the GIL held (the run that
// uses one runs on the thread that holds it).
#pragma once

#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>

#include "rct/control/compensator.hpp"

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
};

/// Wraps a Python object with learn(sample) and compensate(sample) -> Compensation (or None).
class PyCompensator final : public Compensator {
 public:
  /// `period_s`, `T`: the path's period and the sampling time, which each Sample carries.
  PyCompensator(pybind11::object obj, double period_s, double T)
      : obj_(std::move(obj)),
        period_(period_s),
        samples_per_cycle_(std::max(1L, std::lround(period_s / T))) {}
  void learn(const SampleView& s) override;
  void compensate(const SampleView& s, Compensation& c) override;

  /// The first output that was not finite ("Compensation.phi_a, joint 1, was nan at sample 12,
  /// t = 0.012 s"), empty if none: it makes the torque non-finite, so the loop ends the run there
  /// as diverged, and this names the cause in its message.
  const std::string& non_finite() const { return non_finite_; }

 private:
  Sample sample_of(const SampleView& s) const;
  pybind11::object obj_;
  double period_;
  long samples_per_cycle_;
  long calls_ = 0;
  std::string non_finite_;
};

/// A Python value as a joint vector: `joints` numbers (0: any count an arm may have, 2 to 7),
/// finite unless `finite_only` is false, or a ValueError naming `what`.
JointVec joint_vector(const pybind11::handle& v, const std::string& what, int joints,
                      bool finite_only = true);

}  // namespace rct::python
