#include "rct/config/arm_and_task_rows.hpp"

namespace rct {

namespace {

using C = RunConfig;

bool solves_analytically(const C& c) { return !solves_numerically(c.arm, c.task); }

}  // namespace

std::vector<ParameterRow<C>> arm_and_task_rows() {
  return {
      make_row<C>(
          "robot",
          std::string("the arm: ") + kBuiltinRobot +
              " (built in: links 1-3 of the PUMA 560) or a robot file's path (docs/model.md)",
          [](C& c, const std::string& v) {
            c.arm = robot_arm(trim(v));
            c.robot = trim(v);
          },
          [](const C& c) { return c.robot; }),
      choice_row<C>("task.shape", "path of the end point: circle (the paper's) or figure8",
                    RCT_FIELD(task.shape), parse_path_shape, {"circle", "figure8"}),
      triple_row<C>("task.centre_m", "circle centre in the base frame [m]",
                    RCT_FIELD(task.centre_m)),
      number_row<C>("task.diameter_m", "circle diameter [m]", RCT_FIELD(task.diameter_m),
                    positive()),
      triple_row<C>("task.tilt_axis", "axis the circle's plane is tilted about",
                    RCT_FIELD(task.tilt_axis)),
      number_row<C>("task.tilt_deg", "tilt of the circle's plane [deg]", RCT_FIELD(task.tilt_deg)),
      number_row<C>("task.period_s", "time for one cycle P [s]", RCT_FIELD(task.period_s),
                    positive()),
      number_row<C>("task.start_phase_deg", "phase of the start point [deg]",
                    RCT_FIELD(task.start_phase_deg)),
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
          .also([](const C& c) {
            const std::string why = puma_geometry_mismatch(c.arm);
            return c.task.ik != IkMethod::kAnalytic || why.empty()
                       ? std::string()
                       : "the analytic solution needs the PUMA's geometry, and " + c.robot +
                             " is not of it: " + why;
          }),
      triple_row<C>("task.ik_start_rad",
                    "numerical IK: the configuration the path's solution is continuous with [rad]",
                    RCT_FIELD(task.ik_start_rad))
          .matters_when([](const C& c) { return !solves_analytically(c); }),
  };
}

}  // namespace rct
