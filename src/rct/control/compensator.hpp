// The per-run contract of every compensator: what it sees at each controller sample, how it
// learns, and what it returns to the computed-torque law. A registered Scheme (schemes/scheme.hpp)
// makes one per run (Scheme::make_compensator); the simulation loop sees only this interface, so a
// compensator without a network (integral action, adaptive laws, iterative learning) fits the
// same loop as the paper's network schemes.
#pragma once

#include <Eigen/Dense>

#include "rct/control/computed_torque.hpp"
#include "rct/control/tracking_error.hpp"
#include "rct/task/reference.hpp"

namespace rct {

/// What a compensator sees at sample k (t_k = k T): the reference, the measured state (what the
/// controller sees, not the plant's true state), the tracking error of those measurements (its
/// acceleration from the measured velocity's backward difference; zero at k = 0) and the gains.
struct SampleView {
  long k;
  double t_s, T;
  const JointReference& ref;
  const JointVec& q;
  const JointVec& qd;
  const TrackingError& err;
  const Gains& gains;
};

/// The loop calls, at every sample k: learn(learn_view) (from k = 1 on), then
/// compensate(control_view) (up to the last sample but one). The two views are one measurement
/// except at a sample that closes a cycle after which the arm is reset (LoopTiming::
/// reset_each_cycle): learn_view then measures the state the last output produced, control_view
/// the start state the arm was put back at, with err.edd zero (sim/loop_stages.hpp). Where a law
/// updates is its own choice, and both are used:
///  - learn: a law that learns from the error its previous output produced, at that output's
///    activations (the paper's networks, ILC's stored trial);
///  - compensate: a law whose update is part of this sample's output (integral action, Slotine–Li
///    and Lewis' continuous-time adaptive laws, integrated over the sample), so its first update
///    uses the k = 0 error; learn() is then empty.
class Compensator {
 public:
  virtual ~Compensator() = default;
  /// Learns from what the previous sample's compensation produced.
  virtual void learn(const SampleView& s) = 0;
  /// The compensation applied over this sample (only the fields the compensator uses).
  virtual void compensate(const SampleView& s, Compensation& c) = 0;
  /// Values recorded in time series beside the state (a network's outputs), or null.
  virtual const Eigen::VectorXd* recorded() const { return nullptr; }
};

/// The compensator of a scheme that adds nothing (the plain computed-torque law).
class NoCompensation final : public Compensator {
 public:
  void learn(const SampleView&) override {}
  void compensate(const SampleView&, Compensation&) override {}
};

}  // namespace rct
