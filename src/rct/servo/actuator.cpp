#include "rct/servo/actuator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rct {

Actuator::Actuator(const ActuationParams& p, int joints)
    : p_(p), queue_(std::size_t(std::max(p.delay_samples, 0)) + 1) {
  if (p.delay_samples < 0) throw std::invalid_argument("servo.delay_samples must be >= 0");
  if (p.saturate && p.torque_limit_nm.size() != joints)
    throw std::invalid_argument(
        "servo.torque_limit_nm: " + std::to_string(p.torque_limit_nm.size()) + " limits for " +
        std::to_string(joints) + " joints");
}

JointVec Actuator::saturate(const JointVec& tau) const {
  if (!p_.saturate) return tau;
  JointVec out(tau.size());
  for (Eigen::Index i = 0; i < tau.size(); ++i)
    out[i] = std::clamp(tau[i], -p_.torque_limit_nm[i], p_.torque_limit_nm[i]);
  return out;
}

JointVec Actuator::apply(const JointVec& commanded) {
  const long d = p_.delay_samples;
  if (count_ == 0)  // the drive holds the first command until the delayed ones arrive
    std::fill(queue_.begin(), queue_.end(), commanded);
  queue_[std::size_t(count_ % (d + 1))] = commanded;
  ++count_;
  // The slot written d samples ago is the next one in the ring.
  return saturate(queue_[std::size_t(count_ % (d + 1))]);
}

}  // namespace rct
