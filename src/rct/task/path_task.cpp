#include "rct/task/path_task.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "rct/io/number_text.hpp"
#include "rct/robot/kinematics.hpp"
#include "rct/robot/numerical_ik.hpp"

namespace rct {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// Below this |det J| / reach^3 the path counts as too close to a singularity, reach being the sum
// of the arm's lengths (|a| + |d|, or a placed link's hypot(x, y) + |z| in its joint's frame, whose
// z is the joint's axis, so that spinning the frame about it changes nothing and a DH row placed as
// a URDF's joint origin has the row's reach; and the end point's offset), so that an arm scaled
// down keeps the PUMA's margin: 5e-3 m^3 on the PUMA (reach 1.034 m), where the smallest det on the
// default circle is about 0.048 m^3.
constexpr double kMinRelativeJacobianDet = 5e-3 / (1.03395 * 1.03395 * 1.03395);

template <int N>
double reach_m(const SerialChain<N>& chain) {
  double r = chain.end_point_m.norm();
  for (const LinkParams& l : chain.links)
    r += l.placed ? std::hypot(l.placement_m.x(), l.placement_m.y()) + std::abs(l.placement_m.z())
                  : std::abs(l.a_m) + std::abs(l.d_m);
  return r;
}
// Points of one cycle at which the constructor solves and checks the path; the numerical
// solution at any t starts from the nearest of them (1/720 of a cycle away at most).
constexpr int kChecks = 720;
// A path file is checked at four points in its shortest row interval at least (evenly in time,
// since the numerical solution's seeds are looked up so), and at most at 65536.
constexpr int kChecksPerRow = 4, kMaxChecks = 1 << 16;

int checks_of(const PathParams& params) {
  if (params.shape != PathShape::kFile) return kChecks;
  const std::vector<double>& t = params.file->spline.knots();
  double shortest = params.file->spline.period();
  for (std::size_t i = 0; i + 1 < t.size(); ++i) shortest = std::min(shortest, t[i + 1] - t[i]);
  const double wanted = std::ceil(kChecksPerRow * params.file->spline.period() / shortest);
  return int(std::clamp(wanted, double(kChecks), double(kMaxChecks)));
}

std::string describe(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return s.str();
}
// The solution at the path's start: analytic on its branch, or numerical from the stated start.
// IK wraps angles into (-pi, pi]; a joint whose range lies elsewhere (the PUMA's elbow, -225 to
// 45 deg) starts at the turn of the angle inside it, and the path follows from there.
template <int N>
JointVec start_solution(const SerialChain<N>& chain, const PathParams& params, const Vec3& x0,
                        bool numerical) {
  VecN<N> q = VecN<N>::Zero();
  if (numerical) {  // ik_start_rad's count is the arm's (checked by the constructor)
    q = params.ik_start_rad;
    const VecN<N> posture = params.ik_start_rad;
    const IkSolve s = solve_position_ik(chain, x0, q, &posture);
    if (!s.converged)
      throw UnreachableTarget("the numerical inverse kinematics does not reach the path's start " +
                              describe(x0) + " from task.ik_start_rad (" +
                              std::to_string(s.residual_m) + " m off after " +
                              std::to_string(s.iterations) + " steps)");
  } else if constexpr (N == 3) {
    q = puma_inverse_kinematics(chain, x0, params.branch);
  }
  for (int i = 0; i < N; ++i) {
    const LinkParams& l = chain.links[std::size_t(i)];
    for (const double turn : {-2.0 * std::numbers::pi, 2.0 * std::numbers::pi})
      if ((q[i] < l.q_min_rad || q[i] > l.q_max_rad) && q[i] + turn >= l.q_min_rad &&
          q[i] + turn <= l.q_max_rad)
        q[i] += turn;
  }
  return q;
}

// How far from singular the path's Jacobian is, in m^3: |det J| for three joints; for more,
// sqrt(det(J J')) (Yoshikawa's manipulability, the product of J's singular values); for two,
// sqrt(det(J' J)) times the reach, J having two singular values.
template <int N>
double jacobian_measure(const Eigen::Matrix<double, 3, N>& j, [[maybe_unused]] double reach) {
  if constexpr (N == 3) {
    return std::abs(j.determinant());
  } else if constexpr (N > 3) {
    return std::sqrt(std::max(0.0, (j * j.transpose()).determinant()));
  } else {
    return std::sqrt(std::max(0.0, (j.transpose() * j).determinant())) * reach;
  }
}

}  // namespace

const char* to_string(PathShape s) {
  switch (s) {
    case PathShape::kFigureEight:
      return "figure8";
    case PathShape::kFile:
      return "path file";
    case PathShape::kCircle:
      break;
  }
  return "circle";
}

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

bool follows_joint_file(const PathParams& params) {
  return params.shape == PathShape::kFile && params.file &&
         params.file->kind == PathFileKind::kJoints;
}

bool solves_numerically(const AnyChain& chain, const PathParams& params) {
  if (follows_joint_file(params)) return false;
  return params.ik == IkMethod::kNumerical ||
         (params.ik == IkMethod::kAuto && !puma_geometry_mismatch(chain).empty());
}

std::string PathTask::name() const {
  return params_.shape == PathShape::kFile ? params_.file->origin : to_string(params_.shape);
}

std::string PathTask::at(double t_s) const {
  std::ostringstream s;
  s << " at t = " << t_s << " s";
  if (params_.shape == PathShape::kFile) s << " (" << params_.file->rows_at(t_s) << ")";
  return s.str();
}

// One checked point of the path: q_d at t, after `previous` one check before (none at the start).
// The analytic solution is wrapped within pi of the start, so a path that winds a joint around
// jumps a turn half way; no smooth path moves a joint a quarter turn between two checks.
void PathTask::check_point(double t, const JointVec& q, const JointVec* previous,
                           double min_det) const {
  const int n = joint_count(chain_);
  for (int i = 0; previous && i < n; ++i)
    if (std::abs(q[i] - (*previous)[i]) > 0.5 * std::numbers::pi) {
      std::ostringstream s;
      s << name() << " makes joint " << i + 1 << " jump by " << (q[i] - (*previous)[i]) / kDeg
        << " deg" << at(t)
        << (follows_joint_file(params_)
                ? ", a quarter turn between two checks: too fast for a reference"
                : ": it winds the joint around, and q_d cannot repeat");
      throw UnreachableTarget(s.str());
    }
  for (int i = 0; i < n; ++i) {
    const LinkParams& l = std::visit(
        [i](const auto& c) -> const LinkParams& { return c.links[std::size_t(i)]; }, chain_);
    if (q[i] < l.q_min_rad || q[i] > l.q_max_rad) {
      std::ostringstream s;
      s << name() << " leaves joint " << i + 1 << "'s range [" << l.q_min_rad / kDeg << ", "
        << l.q_max_rad / kDeg << "] deg" << at(t) << " (q" << i + 1 << " = " << q[i] / kDeg
        << " deg)";
      throw UnreachableTarget(s.str());
    }
  }
  if (follows_joint_file(params_)) return;  // joint space: no inverse is taken
  const double det = std::visit(
      [&q](const auto& c) {
        constexpr int N = chain_joints<std::decay_t<decltype(c)>>::value;
        ChainFrames<N> f;
        forward_kinematics(c, VecN<N>(q), f);
        return jacobian_measure<N>(position_jacobian(c, f), reach_m(c));
      },
      chain_);
  if (det < min_det) {
    std::ostringstream s;
    s << name() << " passes too close to a singularity" << at(t)
      << (n == 3 ? " (|det J| = " : " (the manipulability measure = ") << det << " m^3, below "
      << min_det << ")";
    throw UnreachableTarget(s.str());
  }
}

namespace {

void check_file(const PathParams& params, int joints) {
  if (!params.file) throw std::invalid_argument("the task names a path file but holds none");
  const PathFile& f = *params.file;
  if (f.spline.period() != params.period_s)
    throw std::invalid_argument(f.origin + "'s cycle lasts " + format_double(f.spline.period()) +
                                " s (its last row's t), but task.period_s is " +
                                format_double(params.period_s) +
                                " s: set task.period_s = " + format_double(f.spline.period()));
  if (f.kind == PathFileKind::kJoints && f.spline.channels() != joints)
    throw std::invalid_argument(f.origin + ":" + std::to_string(f.header_line) + ": " +
                                std::to_string(f.spline.channels()) +
                                " joint angles a row; the arm has " + std::to_string(joints) +
                                " joints");
}

}  // namespace

PathTask::PathTask(const AnyChain& chain, const PathParams& params)
    : chain_(chain), params_(params) {
  if (!(params.period_s > 0.0)) throw std::invalid_argument("circle period must be positive");
  const int n = joint_count(chain);
  if (params.shape == PathShape::kFile) {
    check_file(params, n);
  } else {
    if (!(params.diameter_m > 0.0)) throw std::invalid_argument("circle diameter must be positive");
    if (!(params.tilt_axis.norm() > 0.0))
      throw std::invalid_argument("circle tilt axis must be non-zero");
  }
  const Eigen::AngleAxisd tilt(params.tilt_deg * kDeg, params.tilt_axis.normalized());
  u_ = tilt * Vec3::UnitX();
  v_ = tilt * Vec3::UnitY();
  omega_rad_s_ = 2.0 * std::numbers::pi / params.period_s;
  phase0_rad_ = params.start_phase_deg * kDeg;

  numerical_ = solves_numerically(chain_, params);
  checks_ = checks_of(params);
  if (params.ik == IkMethod::kAnalytic && !follows_joint_file(params))
    if (const std::string why = puma_geometry_mismatch(chain_); !why.empty())
      throw std::invalid_argument("the analytic inverse kinematics needs the PUMA's geometry: " +
                                  why);
  if (numerical_ && params.ik_start_rad.size() != n)
    throw std::invalid_argument("task.ik_start_rad has " +
                                std::to_string(params.ik_start_rad.size()) +
                                " numbers for an arm of " + std::to_string(n) + " joints");
  std::visit([this](const auto& c) { solve_path(c); }, chain_);
}

// Solves the path once, here, and checks every point, so that a run never meets an unreachable
// one; the numerical solution is continued point by point and kept (three joints: as the seeds
// of joint(); other counts: as the knots of q_d's spline).
template <int N>
void PathTask::solve_path(const SerialChain<N>& chain) {
  const PathParams& params = params_;
  const bool joint_file = follows_joint_file(params);
  try {
    q_start_ =
        joint_file ? joint(0.0, {}).q : start_solution(chain, params, cartesian(0.0).x, numerical_);
  } catch (const UnreachableTarget& e) {
    throw UnreachableTarget(name() + " is unreachable" + at(0.0) + ": " + e.what());
  }
  const bool spline = numerical_ && N != 3;
  if (numerical_ && !spline) seeds_.reserve(std::size_t(checks_));
  Eigen::MatrixXd knots;
  if (spline) knots.resize(checks_ + 1, N);
  const VecN<N> posture = numerical_ ? VecN<N>(params.ik_start_rad) : VecN<N>::Zero();
  const double reach = reach_m(chain);
  const double min_det = kMinRelativeJacobianDet * reach * reach * reach;
  JointVec q = q_start_, previous = q_start_;
  for (int k = 0; k < checks_; ++k) {
    const double t = params.period_s * k / checks_;
    if (joint_file) {
      q = joint(t, {}).q;  // the spline's, without the end point joint(t) would compute first
    } else if (numerical_) {
      VecN<N> q_ik = q;
      const IkSolve s = solve_position_ik(chain, cartesian(t).x, q_ik, &posture);
      q = q_ik;
      if (!s.converged)
        throw UnreachableTarget(
            name() + " is unreachable" + at(t) + ": the numerical inverse kinematics stops " +
            std::to_string(s.residual_m) + " m from " + describe(cartesian(t).x));
      if (spline)
        knots.row(k) = q.transpose();
      else
        seeds_.push_back(q);
    } else if constexpr (N == 3) {
      try {
        q = puma_inverse_kinematics(chain, cartesian(t).x, params.branch, &q_start_);
      } catch (const UnreachableTarget& e) {
        throw UnreachableTarget(name() + " is unreachable" + at(t) + ": " + e.what());
      }
    }
    check_point(t, q, k > 0 ? &previous : nullptr, min_det);
    previous = q;
  }
  if (joint_file) return;  // its rows close the path
  // The task repeats: the solution continued over a whole cycle must come back to where it
  // started. A path that winds a joint once around (a circle about the base axis) cannot, and q_d
  // would jump a turn at every cycle's end.
  VecN<N> end = q;
  solve_position_ik(chain, cartesian(params.period_s).x, end, &posture);
  for (int i = 0; i < N; ++i)
    if (std::abs(end[i] - q_start_[i]) > 1e-6) {
      std::ostringstream s;
      s << name() << " winds joint " << i + 1 << " by " << (end[i] - q_start_[i]) / kDeg
        << " deg a cycle: the repeated task needs q_d to return to its start";
      throw UnreachableTarget(s.str());
    }
  if (!spline) return;
  knots.row(checks_) = knots.row(0);
  std::vector<double> t(std::size_t(checks_) + 1);
  for (int k = 0; k <= checks_; ++k) t[std::size_t(k)] = params.period_s * k / checks_;
  joint_spline_ = std::make_shared<const PeriodicSpline>(std::move(t), std::move(knots));
}

CartesianReference PathTask::cartesian(double t_s) const {
  CartesianReference ref;
  if (params_.shape == PathShape::kFile) {
    if (params_.file->kind == PathFileKind::kWaypoints) {
      params_.file->spline.evaluate(t_s, ref.x, ref.xd, ref.xdd);
      return ref;
    }
    const JointReference q = joint(t_s, ref);
    std::visit(
        [&q, &ref](const auto& c) {
          constexpr int N = chain_joints<std::decay_t<decltype(c)>>::value;
          ChainFrames<N> f;
          forward_kinematics(c, VecN<N>(q.q), f);
          const Eigen::Matrix<double, 3, N> j = position_jacobian(c, f);
          ref.x = end_point(c, f);
          const VecN<N> qd = q.qd, qdd = q.qdd;
          ref.xd = j * qd;
          ref.xdd = j * qdd + position_jacobian_dot(c, f, qd) * qd;
        },
        chain_);
    return ref;
  }
  const double r = 0.5 * params_.diameter_m;
  const double ph = omega_rad_s_ * t_s + phase0_rad_;
  const double c = std::cos(ph), s = std::sin(ph);
  const double w = omega_rad_s_;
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
  if (follows_joint_file(params_) || joint_spline_) {
    const PeriodicSpline& spline = joint_spline_ ? *joint_spline_ : params_.file->spline;
    const Eigen::Index n = spline.channels();
    ref.q.resize(n);
    ref.qd.resize(n);
    ref.qdd.resize(n);
    spline.evaluate(t_s, ref.q, ref.qd, ref.qdd);
    return ref;
  }
  const Chain3& chain = std::get<Chain3>(chain_);  // other counts follow a spline
  if (numerical_) {
    const double cycles = t_s / params_.period_s;
    const long nearest = std::lround((cycles - std::floor(cycles)) * checks_) % checks_;
    VecN<kJoints> q = seeds_[std::size_t(nearest)];
    const IkSolve s = solve_position_ik(chain, x.x, q);
    ref.q = q;
    if (!s.converged) {
      std::ostringstream m;
      m << "the numerical inverse kinematics stops " << s.residual_m << " m from the path"
        << at(t_s);
      throw UnreachableTarget(m.str());
    }
  } else {
    ref.q = puma_inverse_kinematics(chain, x.x, params_.branch, &q_start_);
  }
  ChainFrames<kJoints> f;
  forward_kinematics(chain, ref.q, f);
  const Eigen::PartialPivLU<MatN<kJoints>> lu(position_jacobian(chain, f));
  // Solved into fixed-size vectors: a solve into a JointVec takes the dynamic-size triangular
  // kernels, which round otherwise.
  const VecN<kJoints> qd = lu.solve(x.xd);
  const VecN<kJoints> qdd = lu.solve(x.xdd - position_jacobian_dot(chain, f, qd) * qd);
  ref.qd = qd;
  ref.qdd = qdd;
  return ref;
}

}  // namespace rct
