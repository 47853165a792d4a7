// The measurement chain of one joint set: encoder quantization, Gaussian noise, and the velocity
// estimate the controller and the training signal see. The measures (E_p, E_v, E_c) keep using
// the true state; only the loop sees these.
#pragma once

#include "rct/random/random_stream.hpp"
#include "rct/robot/any_chain.hpp"
#include "rct/servo/servo_params.hpp"

namespace rct {

class Sensor {
 public:
  /// `chain` gives the gear ratios the encoder counts are reflected through; T the sample time.
  /// Throws std::invalid_argument unless p has one encoder count per joint.
  Sensor(const SensingParams& p, const AnyChain& chain, double sample_time_s);

  /// Whether every option is the ideal one (measured = true, bit for bit).
  bool ideal() const { return ideal_; }
  /// Joint resolution 2 pi / (counts |G|) [rad], 0 where the encoder is ideal.
  const JointVec& resolution() const { return resolution_; }

  /// The measurement at one sample from the true state; call once per sample, in order (the
  /// noise stream and the velocity estimate advance with each call).
  void measure(const JointVec& q, const JointVec& qd, JointVec& q_m, JointVec& qd_m);

  /// The next measure() starts the velocity estimate afresh, as at t = 0 (the arm brought back to
  /// the start of the task).
  void restart() { first_ = true; }

  /// q on the encoder grid (nearest count), joint by joint.
  JointVec quantize(const JointVec& q) const;

 private:
  SensingParams p_;
  double T_;
  bool ideal_;
  JointVec resolution_;
  double alpha_;  // filter gain 1 - exp(-2 pi f_c T)
  RandomStream noise_;
  bool first_ = true;
  JointVec q_prev_, qd_est_;
};

}  // namespace rct
