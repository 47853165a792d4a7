// Which joint moves (almost) no inertia at a configuration: the test robot files and the run's
// assembly apply to D(q) before an integrator meets a singular mass matrix.
#pragma once

#include "rct/types.hpp"

namespace rct {

/// The first joint (0-based, in the chain's order) whose pivot in the unpivoted Cholesky
/// factorisation of D is at most `relative` of D's largest diagonal entry (squared pivot against
/// the entry), or -1 when D is positive definite with every pivot above it. The pivot of joint j
/// is the inertia joint j moves that joints before it do not: zero for a joint whose links are
/// massless and rotor-free at q. D is square, of any size.
int weak_joint(const Eigen::Ref<const Eigen::MatrixXd>& d, double relative = 1e-10);

}  // namespace rct
