#include "rct/schemes/network_compensator.hpp"

#include <stdexcept>

namespace rct {

namespace {
MlpParams layout(const OutputMap& scheme, int joints, MlpParams p) {
  if (scheme.output_count(joints) < 1)
    throw std::invalid_argument("NetworkCompensator: the scheme has no network outputs");
  p.inputs = 3 * joints;
  p.outputs = scheme.output_count(joints);
  return p;
}
}  // namespace

NetworkCompensator::NetworkCompensator(const OutputMap& scheme,
                                       std::unique_ptr<TrainingSignal> signal,
                                       const NetworkLearning& p, int joints)
    : scheme_(scheme),
      signal_(std::move(signal)),
      p_(p),
      net_(layout(scheme, joints, p.network)),
      input_(Eigen::VectorXd::Zero(3 * joints)),
      out_error_(Eigen::VectorXd::Zero(scheme.output_count(joints))) {}

void NetworkCompensator::learn(const SampleView& s) {
  scheme_.output_error(signal_->compute(s.err, s.gains), s.gains, p_.output_error, out_error_);
  net_.learn(out_error_, p_.eta, p_.alpha);
}

void NetworkCompensator::compensate(const SampleView& s, Compensation& c) {
  input_ << s.ref.q * p_.input_scale[0], s.ref.qd * p_.input_scale[1],
      s.ref.qdd * p_.input_scale[2];
  scheme_.apply(net_.forward(input_), c);
}

}  // namespace rct
