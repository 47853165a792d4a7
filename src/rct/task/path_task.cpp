#include "rct/task/path_task.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <sstream>

#include "rct/robot/kinematics.hpp"
#include "rct/robot/numerical_ik.hpp"

namespace rct {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Below this |det J| (m^3) the path counts as too close to a singularity: the smallest det on the
// default circle is about 0.048 m^3.
constexpr double kMinJacobianDet = 5e-3;
// Points of one cycle at which the constructor solves and checks the path; the numerical
// solution at any t starts from the nearest of them (1/720 of a cycle away at most).
constexpr int kChecks = 720;

std::string describe(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return s.str();
}
}  // namespace

const char* to_string(PathShape s) { return s == PathShape::kCircle ? "circle" : "figure8"; }

PathShape parse_path_shape(const std::string& s) {
  if (s == "circle") return PathShape::kCircle;
  if (s == "figure8") return PathShape::kFigureEight;
  throw std::invalid_argument("path shape '" + s + "' is not one of: circle, figure8");
}

const char* to_string(IkMethod m) {
  switch (m) {
    case IkMethod::kAnalytic:
      return "analytic";
    case IkMethod::kNumerical:
      return "numerical";
    case IkMethod::kAuto:
      break;
  }
  return "auto";
}

IkMethod parse_ik_method(const std::string& s) {
  if (s == "auto") return IkMethod::kAuto;
  if (s == "analytic") return IkMethod::kAnalytic;
  if (s == "numerical") return IkMethod::kNumerical;
  throw std::invalid_argument("inverse kinematics '" + s +
                              "' is not one of: auto, analytic, numerical");
}

bool solves_numerically(const Chain3& chain, const PathParams& params) {
  return params.ik == IkMethod::kNumerical ||
         (params.ik == IkMethod::kAuto && !puma_geometry_mismatch(chain).empty());
}

PathTask::PathTask(const Chain3& chain, const PathParams& params) : chain_(chain), params_(params) {
  if (!(params.diameter_m > 0.0)) throw std::invalid_argument("circle diameter must be positive");
  if (!(params.period_s > 0.0)) throw std::invalid_argument("circle period must be positive");
  if (!(params.tilt_axis.norm() > 0.0))
    throw std::invalid_argument("circle tilt axis must be non-zero");
  const Eigen::AngleAxisd tilt(params.tilt_deg * kDeg, params.tilt_axis.normalized());
  u_ = tilt * Vec3::UnitX();
  v_ = tilt * Vec3::UnitY();
  omega_rad_s_ = 2.0 * std::numbers::pi / params.period_s;
  phase0_rad_ = params.start_phase_deg * kDeg;

  numerical_ = solves_numerically(chain_, params);
  if (params.ik == IkMethod::kAnalytic)
    if (const std::string why = puma_geometry_mismatch(chain_); !why.empty())
      throw std::invalid_argument("the analytic inverse kinematics needs the PUMA's geometry: " +
                                  why);
  if (numerical_) {
    q_start_ = params.ik_start_rad;
    const IkSolve s = solve_position_ik(chain_, cartesian(0.0).x, q_start_);
    if (!s.converged)
      throw UnreachableTarget("the numerical inverse kinematics does not reach the path's start " +
                              describe(cartesian(0.0).x) + " from task.ik_start_rad (" +
                              std::to_string(s.residual_m) + " m off after " +
                              std::to_string(s.iterations) + " steps)");
  } else {
    q_start_ = puma_inverse_kinematics(chain_, cartesian(0.0).x, params.branch);
  }
  // IK wraps angles into (-pi, pi]; a joint whose range lies elsewhere (the PUMA's elbow, -225
  // to 45 deg) starts at the turn of the angle inside it, and the path follows from there.
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams& l = chain_.links[i];
    for (const double turn : {-2.0 * std::numbers::pi, 2.0 * std::numbers::pi})
      if ((q_start_[i] < l.q_min_rad || q_start_[i] > l.q_max_rad) &&
          q_start_[i] + turn >= l.q_min_rad && q_start_[i] + turn <= l.q_max_rad)
        q_start_[i] += turn;
  }
  // Check the whole path once, here, so that a run never meets an unreachable point; the
  // numerical solution is continued point by point and kept as the seeds of joint().
  if (numerical_) seeds_.reserve(kChecks);
  JointVec q = q_start_;
  for (int k = 0; k < kChecks; ++k) {
    const double t = params.period_s * k / kChecks;
    if (numerical_) {
      const IkSolve s = solve_position_ik(chain_, cartesian(t).x, q);
      if (!s.converged)
        throw UnreachableTarget(to_string(params.shape) + std::string(" is unreachable at t = ") +
                                std::to_string(t) + " s: the numerical inverse kinematics stops " +
                                std::to_string(s.residual_m) + " m from " +
                                describe(cartesian(t).x));
      seeds_.push_back(q);
    } else {
      q = puma_inverse_kinematics(chain_, cartesian(t).x, params.branch, &q_start_);
    }
    for (int i = 0; i < kJoints; ++i) {
      const LinkParams& l = chain_.links[i];
      if (q[i] < l.q_min_rad || q[i] > l.q_max_rad) {
        std::ostringstream s;
        s << to_string(params.shape) << " leaves joint " << i + 1 << "'s range ["
          << l.q_min_rad / kDeg << ", " << l.q_max_rad / kDeg << "] deg at t = " << t << " s (q"
          << i + 1 << " = " << q[i] / kDeg << " deg)";
        throw UnreachableTarget(s.str());
      }
    }
    ChainFrames<kJoints> f;
    forward_kinematics(chain_, q, f);
    const double det = position_jacobian(chain_, f).determinant();
    if (std::abs(det) < kMinJacobianDet) {
      std::ostringstream s;
      s << to_string(params.shape) << " passes too close to a singularity at t = " << t
        << " s (|det J| = " << std::abs(det) << " m^3)";
      throw UnreachableTarget(s.str());
    }
  }
}

CartesianReference PathTask::cartesian(double t_s) const {
  const double r = 0.5 * params_.diameter_m;
  const double ph = omega_rad_s_ * t_s + phase0_rad_;
  const double c = std::cos(ph), s = std::sin(ph);
  const double w = omega_rad_s_;
  CartesianReference ref;
  if (params_.shape == PathShape::kFigureEight) {
    const double c2 = std::cos(2 * ph), s2 = std::sin(2 * ph);
    ref.x = params_.centre_m + r * (s * u_ + 0.5 * s2 * v_);
    ref.xd = r * w * (c * u_ + c2 * v_);
    ref.xdd = -r * w * w * (s * u_ + 2.0 * s2 * v_);
    return ref;
  }
  ref.x = params_.centre_m + r * (c * u_ + s * v_);
  ref.xd = r * w * (-s * u_ + c * v_);
  ref.xdd = -r * w * w * (c * u_ + s * v_);
  return ref;
}

JointReference PathTask::joint(double t_s, const CartesianReference& x) const {
  JointReference ref;
  if (numerical_) {
    const double cycles = t_s / params_.period_s;
    const long nearest = std::lround((cycles - std::floor(cycles)) * kChecks) % kChecks;
    ref.q = seeds_[std::size_t(nearest)];
    const IkSolve s = solve_position_ik(chain_, x.x, ref.q);
    if (!s.converged) {
      std::ostringstream m;
      m << "the numerical inverse kinematics stops " << s.residual_m
        << " m from the path at t = " << t_s << " s";
      throw UnreachableTarget(m.str());
    }
  } else {
    ref.q = puma_inverse_kinematics(chain_, x.x, params_.branch, &q_start_);
  }
  ChainFrames<kJoints> f;
  forward_kinematics(chain_, ref.q, f);
  const Eigen::PartialPivLU<JointMat> lu(position_jacobian(chain_, f));
  ref.qd = lu.solve(x.xd);
  ref.qdd = lu.solve(x.xdd - position_jacobian_dot(chain_, f, ref.qd) * ref.qd);
  return ref;
}

}  // namespace rct
