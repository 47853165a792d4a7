// The nominal model: scales, Corke-style random perturbation, friction and rotor switches.
#include "rct/control/model_error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "rct/robot/puma560.hpp"

namespace rct {
namespace {

TEST(ModelError, PerturbDrawsIndependentFactorsWithinTheBandFromTheSeed) {
  const Chain3 plant = puma560();
  ModelError e;
  e.mass_scale = Vec3(1.0, 1.0, 1.0);
  e.inertia_scale = Vec3(1.0, 1.0, 1.0);
  EXPECT_EQ(nominal_model(plant, e).links[1].mass_kg, plant.links[1].mass_kg);  // p = 0: exact
  e.perturb = 0.3;
  std::vector<double> factors;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    e.perturb_seed = seed;
    const Chain3 a = nominal_model(plant, e), b = nominal_model(plant, e);
    for (int i = 0; i < kJoints; ++i) {
      EXPECT_EQ(a.links[i].mass_kg, b.links[i].mass_kg);  // seeded: repeatable
      if (plant.links[i].mass_kg > 0) {  // Corke's link 1 has no mass (it turns about its axis)
        const double fm = a.links[i].mass_kg / plant.links[i].mass_kg;
        EXPECT_GE(fm, 0.7);
        EXPECT_LE(fm, 1.3);
        factors.push_back(fm);
      }
      // Inertia gets its own factor: the tensor is scaled whole, by something in the band.
      const double fi = a.links[i].inertia_kgm2.norm() / plant.links[i].inertia_kgm2.norm();
      if (plant.links[i].inertia_kgm2.norm() > 0) {
        EXPECT_GE(fi, 0.7 - 1e-12);
        EXPECT_LE(fi, 1.3 + 1e-12);
      }
    }
  }
  // The factors cover the band, not one value (100 draws from U[0.7, 1.3]).
  EXPECT_LT(*std::min_element(factors.begin(), factors.end()), 0.75);
  EXPECT_GT(*std::max_element(factors.begin(), factors.end()), 1.25);
  e.perturb_seed = 1;
  const double m2 = nominal_model(plant, e).links[1].mass_kg;
  e.perturb_seed = 2;
  EXPECT_NE(nominal_model(plant, e).links[1].mass_kg, m2);
}

TEST(ModelError, PerturbMultipliesTheScales) {
  const Chain3 plant = puma560();
  ModelError a;  // default scales 0.8
  a.perturb = 0.2;
  ModelError b = a;
  b.mass_scale = Vec3(1.0, 1.0, 1.0);
  for (int i = 0; i < kJoints; ++i)
    EXPECT_NEAR(nominal_model(plant, a).links[i].mass_kg,
                0.8 * nominal_model(plant, b).links[i].mass_kg, 1e-12);
}

}  // namespace
}  // namespace rct
