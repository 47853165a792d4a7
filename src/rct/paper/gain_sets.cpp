#include "rct/paper/gain_sets.hpp"

#include <stdexcept>

namespace rct {

Gains gain_set(const std::string& name, int joints) {
  Gains g;
  if (name == "high") {
    g.kd = JointVec::Constant(joints, 50.0);
    g.kp = JointVec::Constant(joints, 625.0);
  } else if (name == "low") {
    g.kd = JointVec::Constant(joints, 10.0);
    g.kp = JointVec::Constant(joints, 25.0);
  } else {
    throw std::invalid_argument("gain set '" + name + "' is not one of: high, low");
  }
  return g;
}

}  // namespace rct
