#include "rct/config/arm_and_task_rows.hpp"

#include "rct/io/number_text.hpp"

namespace rct {

namespace {

using C = RunConfig;

bool solves_analytically(const C& c) {
  return !follows_joint_file(c.task) && !solves_numerically(c.arm, c.task);
}
bool is_shape(const C& c) { return c.task.shape != PathShape::kFile; }

// The robot's choice of the dynamics form, while model.dynamics is unset.
void choose_dynamics(C& c) {
  c.dynamics_set = false;
  c.dynamics = closed_form_mismatch(c.arm).empty() ? DynamicsForm::kClosedForm : DynamicsForm::kRne;
}
bool solves_inverse(const C& c) { return !follows_joint_file(c.task); }

// task.shape: a named shape, or a path file read here, at the edge (task/path_file.hpp).
ParameterRow<C> shape_row() {
  ParameterRow<C> r = make_row<C>(
      "task.shape",
      "path of the end point: circle (the paper's), figure8, or a path file's path (CSV of "
      "t,x,y,z waypoints or t,q_1,...,q_N joint angles; docs/model.md)",
      [](C& c, const std::string& v) {
        const std::string value = trim(v);
        if (value == "circle" || value == "figure8") {
          c.task.shape = parse_path_shape(value);
          c.task.file = nullptr;
        } else {
          c.task.file = read_path_file(value);
          c.task.shape = PathShape::kFile;
        }
      },
      [](const C& c) {
        return c.task.shape == PathShape::kFile ? c.task.file->origin
                                                : std::string(to_string(c.task.shape));
      });
  r.choices = {"circle", "figure8"};
  return std::move(r).also([](const C& c) -> std::string {
    if (c.task.shape != PathShape::kFile) return "";
    const PathFile& f = *c.task.file;
    if (f.spline.period() != c.task.period_s)
      return f.origin + "'s cycle lasts " + format_double(f.spline.period()) +
             " s (its last row's t) but task.period_s is " + format_double(c.task.period_s) +
             " s: set task.period_s = " + format_double(f.spline.period());
    if (f.kind == PathFileKind::kJoints && f.spline.channels() != c.joints())
      return f.origin + ":" + std::to_string(f.header_line) + ": " +
             std::to_string(f.spline.channels()) + " joint angles a row, and the arm " + c.robot +
             " has " + std::to_string(c.joints()) + " joints";
    return "";
  });
}

}  // namespace

std::vector<ParameterRow<C>> arm_and_task_rows() {
  return {
      make_row<C>(
          "robot",
          std::string("the arm: ") + kBuiltinRobot +
              " (built in: links 1-3 of the PUMA 560), or the path of a robot file or a URDF "
              "of 2 to 7 joints (docs/model.md); per-joint keys set to one number on every joint "
              "keep it on every joint of the new arm; until model.dynamics is set, the robot "
              "chooses it (closed_form where it describes the arm, else rne)",
          [](C& c, const std::string& v) {
            c.arm = robot_arm(trim(v));
            c.robot = trim(v);
            fit_to_arm(c);
            if (!c.dynamics_set) choose_dynamics(c);
          },
          [](const C& c) { return c.robot; }),
      shape_row(),
      triple_row<C>("task.centre_m", "circle centre in the base frame [m]",
                    RCT_FIELD(task.centre_m))
          .matters_when(is_shape),
      number_row<C>("task.diameter_m", "circle diameter [m]", RCT_FIELD(task.diameter_m),
                    positive())
          .matters_when(is_shape),
      triple_row<C>("task.tilt_axis", "axis the circle's plane is tilted about",
                    RCT_FIELD(task.tilt_axis))
          .matters_when(is_shape),
      number_row<C>("task.tilt_deg", "tilt of the circle's plane [deg]", RCT_FIELD(task.tilt_deg))
          .matters_when(is_shape),
      number_row<C>("task.period_s", "time for one cycle P [s] (a path file's: its last row's t)",
                    RCT_FIELD(task.period_s), positive()),
      number_row<C>("task.start_phase_deg", "phase of the start point [deg]",
                    RCT_FIELD(task.start_phase_deg))
          .matters_when(is_shape),
      choice_row<C>("task.shoulder", "analytic IK's branch: right or left",
                    RCT_FIELD(task.branch.shoulder), parse_shoulder, {"right", "left"})
          .matters_when(solves_analytically),
      choice_row<C>("task.elbow", "analytic IK's branch: up or down", RCT_FIELD(task.branch.elbow),
                    parse_elbow, {"up", "down"})
          .matters_when(solves_analytically),
      choice_row<C>("task.ik",
                    "how q_d is solved: auto (analytic on the PUMA's geometry, else numerical), "
                    "analytic or numerical",
                    RCT_FIELD(task.ik), parse_ik_method, {"auto", "analytic", "numerical"})
          .matters_when(solves_inverse)
          .also([](const C& c) {
            const std::string why = puma_geometry_mismatch(c.arm);
            return c.task.ik != IkMethod::kAnalytic || why.empty() || follows_joint_file(c.task)
                       ? std::string()
                       : "the analytic solution needs the PUMA's geometry, and " + c.robot +
                             " is not of it: " + why;
          }),
      joint_row<C>("task.ik_start_rad",
                   "numerical IK: the configuration the path's solution is continuous with, and "
                   "an arm of more than three joints' posture [rad]",
                   RCT_FIELD(task.ik_start_rad), arm_joints)
          .matters_when([](const C& c) { return solves_numerically(c.arm, c.task); }),
  };
}

ParameterRow<C> dynamics_row() {
  ParameterRow<C> r = choice_row<C>(
      "model.dynamics",
      "how the plant and nominal model evaluate D, h: closed_form (generated) or rne; unset or "
      "auto, the robot chooses (closed_form where it describes the arm)",
      RCT_FIELD(dynamics), parse_dynamics_form, {"closed_form", "rne"});
  r.set = [set = r.set](C& c, const std::string& v) {
    if (trim(v) == "auto") return choose_dynamics(c);  // a result rerun on another arm
    set(c, v);
    c.dynamics_set = true;
  };
  return r;
}

}  // namespace rct
