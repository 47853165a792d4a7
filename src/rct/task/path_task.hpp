// The task: the end point follows a closed path in 3-D (the paper's circle, or a figure eight,
// traversed at constant speed), or a path file's rows (waypoints or joint angles) are followed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rct/robot/puma560.hpp"
#include "rct/task/path_file.hpp"
#include "rct/task/reference.hpp"

namespace rct {

/// The end point's closed path in its (tilted) plane: the paper's circle, or a figure eight
/// (Gerono's lemniscate, x = r sin(phi) u + (r/2) sin(2 phi) v: as wide as the circle, half as
/// tall, crossing itself at the centre) as a second task that the compensators were not chosen on;
/// or a path file (path_file.hpp).
enum class PathShape { kCircle, kFigureEight, kFile };
const char* to_string(PathShape s);
/// "circle" or "figure8" (a path file is named by its path, and read by read_path_file).
PathShape parse_path_shape(const std::string& s);

/// How q_d is solved from the path: the PUMA's analytic solution on a named branch, or damped
/// least squares (robot/numerical_ik.hpp) continued along the path from a stated start
/// configuration. kAuto: the analytic solution where the arm has the PUMA's geometry, else the
/// numerical one. An arm of other than three joints has no square Jacobian to invert for qd_d and
/// qdd_d: its q_d is the periodic cubic spline through the numerical solutions at the checked
/// points of a cycle (720 at least), qd_d and qdd_d the spline's derivatives; an arm of more than
/// three joints is solved with ik_start_rad as its posture (the self-motion's nearest point to
/// it), so that q_d is a function of the point and repeats.
enum class IkMethod { kAuto, kAnalytic, kNumerical };
const char* to_string(IkMethod m);
IkMethod parse_ik_method(const std::string& s);

/// A circle (or figure eight) of the end point, tilted out of the horizontal plane.
///
/// Default: centre (0.50, 0.15, 0.10) m in the PUMA base frame (the shoulder), diameter 0.30 m,
/// tilted 45 deg about the base x axis, period 4 s, starting at phase 0. The centre keeps the wrist
/// centre between about 0.37 and 0.67 m of planar reach (the arm reaches 0.864 m, and the shoulder
/// offset d3 = 0.150 m), so the path stays clear of the elbow-stretched and the shoulder
/// singularities, and no joint comes near +-pi on the right-shoulder, elbow-up branch.
struct PathParams {
  PathShape shape = PathShape::kCircle;
  Vec3 centre_m{0.50, 0.15, 0.10};
  double diameter_m = 0.30;
  Vec3 tilt_axis{1.0, 0.0, 0.0};  ///< the path's plane is the x-y plane turned about this axis
  double tilt_deg = 45.0;
  double period_s = 4.0;
  double start_phase_deg = 0.0;
  IkBranch branch{};
  IkMethod ik = IkMethod::kAuto;
  /// Where the numerical solution starts: the path's first point is solved from here, and every
  /// later point from the one before, so q_d is the solution continuous with this configuration.
  /// One per joint; an arm of more than three joints' posture too.
  JointVec ik_start_rad = JointVec::Zero(kJoints);
  /// kFile: the file read (its period must be period_s; centre, diameter, tilt and phase unused).
  std::shared_ptr<const PathFile> file;
};

/// Whether `params` follows a path file of joint angles (no inverse kinematics at all).
bool follows_joint_file(const PathParams& params);

/// Whether `params` solves q_d numerically on `chain` (kAuto resolved).
bool solves_numerically(const AnyChain& chain, const PathParams& params);

/// The path as a joint-space reference: q_d by inverse kinematics (analytic on a PUMA-geometry
/// chain, or numerical), qdot_d = J^{-1} xdot, qddot_d = J^{-1} (xddot - Jdot qdot_d).
class PathTask {
 public:
  /// Throws std::invalid_argument for a non-positive diameter or period or a zero tilt axis, a
  /// path file whose period is not period_s or whose joints are not the arm's, and
  /// UnreachableTarget when a point of the path (sampled finely) is out of reach, near a
  /// singularity (|det J| below a threshold; not checked for a joint file, which needs no
  /// inverse) or outside a joint's range (LinkParams limits), and std::invalid_argument when the
  /// analytic solution is asked of an arm it does not describe.
  PathTask(const AnyChain& chain, const PathParams& params);

  /// The end point's desired motion (a joint file's: its forward kinematics).
  CartesianReference cartesian(double t_s) const;
  JointReference joint(double t_s) const { return joint(t_s, cartesian(t_s)); }
  /// The joint reference at t of the path's point x = cartesian(t) (the numerical solution starts
  /// from the solution the constructor found nearest t in the cycle; the analytic one needs no
  /// start; a joint file's reference is its spline's, whatever x). Throws UnreachableTarget if the
  /// numerical solution fails there.
  JointReference joint(double t_s, const CartesianReference& x) const;
  const PathParams& params() const { return params_; }
  /// The arm whose kinematics turn the path into joint motion.
  const AnyChain& chain() const { return chain_; }
  /// Unit vectors spanning the path's plane, and its normal.
  const Vec3& u() const { return u_; }
  const Vec3& v() const { return v_; }
  Vec3 normal() const { return u_.cross(v_); }
  /// " at t = 1.5 s", and for a path file the rows either side ("(path.csv lines 7-8)").
  std::string at(double t_s) const;

 private:
  std::string name() const;
  void check_point(double t, const JointVec& q, const JointVec* previous, double min_det) const;
  template <int N>
  void solve_path(const SerialChain<N>& chain);

  AnyChain chain_;
  PathParams params_;
  Vec3 u_, v_;
  JointVec q_start_;  ///< IK at t = 0; later analytic solutions are wrapped within pi of it
  bool numerical_ = false;
  int checks_;                   ///< points of a cycle solved and checked by the constructor
  std::vector<JointVec> seeds_;  ///< numerical, three joints: the solution at the checked points
  /// Numerical, other than three joints: q_d through the solutions at the checked points.
  std::shared_ptr<const PeriodicSpline> joint_spline_;
  double omega_rad_s_;
  double phase0_rad_;
};

}  // namespace rct
