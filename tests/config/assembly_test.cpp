// A run assembled from its configuration (config/assembly.hpp): the plant's friction scales.
#include "rct/config/assembly.hpp"

#include <gtest/gtest.h>

#include "rct/config/parameters.hpp"

namespace rct {
namespace {

// Scales of zero on both kinds of friction are the frictionless plant; a larger Coulomb scale
// makes the uncompensated error larger (friction is unmodelled by default).
TEST(FrictionScales, ZeroScalesAreTheFrictionlessPlantAndLargerScalesHurt) {
  RunConfig zero;
  set_parameter(zero, "model.coulomb_scale", "0");
  set_parameter(zero, "model.viscous_scale", "0");
  RunConfig none;
  none.plant_friction = false;
  const RunResult a = run_closed_loop(zero), b = run_closed_loop(none);
  EXPECT_NEAR(a.metrics.position.sum_squared() / b.metrics.position.sum_squared(), 1.0, 1e-9);
  EXPECT_NEAR(a.metrics.velocity.sum_squared() / b.metrics.velocity.sum_squared(), 1.0, 1e-9);

  RunConfig base, more;
  set_parameter(more, "model.coulomb_scale", "2");
  const RunResult r1 = run_closed_loop(base), r2 = run_closed_loop(more);
  EXPECT_GT(r2.metrics.velocity.sum_squared(), 1.5 * r1.metrics.velocity.sum_squared());
  RunConfig per_joint;
  set_parameter(per_joint, "model.viscous_scale", "1,2,0.5");
  EXPECT_EQ(get_parameter(per_joint, "model.viscous_scale"), "1,2,0.5");
  set_parameter(per_joint, "model.viscous_scale", "-1");
  EXPECT_THROW(validate(per_joint), ConfigError);
}

}  // namespace
}  // namespace rct
