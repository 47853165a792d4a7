// The rows of the arm a run simulates and the task it follows (robot, task.*): which chain, which
// path, and how the path becomes a joint reference. Part of the one parameter table
// (parameters.hpp), in its order.
#pragma once

#include <vector>

#include "rct/config/run_config.hpp"
#include "rct/params/parameter_row.hpp"

namespace rct {

std::vector<ParameterRow<RunConfig>> arm_and_task_rows();

/// model.dynamics: once set, it is the run's, whatever robot comes after; until then, or set to
/// auto, the robot chooses (the closed form where it describes the arm, else rne).
ParameterRow<RunConfig> dynamics_row();

}  // namespace rct
