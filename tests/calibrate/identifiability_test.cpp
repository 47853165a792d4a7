// Local identifiability against closed-form Jacobians: the finite differences reproduce a known
// Jacobian, the singular values of a rank-deficient one are the known ones, and the directions it
// cannot see are named as the parameters that trade off or the one the residuals ignore.
#include "rct/calibrate/identifiability.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rct {
namespace {

TEST(Identifiability, FiniteDifferencesReproduceAClosedFormJacobian) {
  // r(u) = (sin 3u0, u0 u1, exp(u1)): J = [[3 cos 3u0, 0], [u1, u0], [0, exp(u1)]].
  const ResidualFunction r = [](const std::vector<double>& u) {
    return std::vector<double>{std::sin(3 * u[0]), u[0] * u[1], std::exp(u[1])};
  };
  const std::vector<double> u0 = {0.3, 0.6};
  const Identifiability id = local_identifiability(r, u0, {"a", "b"}, 1e-4, 1e-3);
  ASSERT_EQ(id.jacobian.size(), 3u);
  const double expected[3][2] = {{3 * std::cos(0.9), 0}, {0.6, 0.3}, {0, std::exp(0.6)}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(id.jacobian[i][j], expected[i][j], 1e-7) << i << j;
  EXPECT_EQ(id.rank, 2);
  EXPECT_TRUE(id.unseen.empty());
}

TEST(Identifiability, OneSidedAtABound) {
  // At u = 1 the step goes inward only; a linear residual's slope is still exact.
  const ResidualFunction r = [](const std::vector<double>& u) {
    return std::vector<double>{2 * u[0] - 1};
  };
  const Identifiability id = local_identifiability(r, {1.0}, {"a"}, 1e-3, 1e-3);
  EXPECT_NEAR(id.jacobian[0][0], 2.0, 1e-12);
}

TEST(Identifiability, ATradeOffIsNamed) {
  // r = (a + b - 1, 2 (a + b) - 2, c - 0.5): J^T J has eigenvalues 10, 1, 0, so the singular
  // values are sqrt(10), 1, 0 and the null direction is (1, -1, 0)/sqrt2.
  const ResidualFunction r = [](const std::vector<double>& u) {
    return std::vector<double>{u[0] + u[1] - 1, 2 * (u[0] + u[1]) - 2, u[2] - 0.5};
  };
  const Identifiability id =
      local_identifiability(r, {0.4, 0.5, 0.5}, {"mass", "inertia", "coulomb"}, 1e-3, 0.05);
  ASSERT_EQ(id.singular_values.size(), 3u);
  EXPECT_NEAR(id.singular_values[0], std::sqrt(10.0), 1e-9);
  EXPECT_NEAR(id.singular_values[1], 1.0, 1e-9);
  EXPECT_NEAR(id.singular_values[2], 0.0, 1e-9);
  EXPECT_EQ(id.rank, 2);
  ASSERT_EQ(id.unseen.size(), 1u);
  const UnseenDirection& d = id.unseen[0];
  EXPECT_NEAR(std::abs(d.direction[0]), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(d.direction[0] + d.direction[1], 0.0, 1e-9);
  EXPECT_NEAR(d.direction[2], 0.0, 1e-9);
  EXPECT_NE(d.text.find("trade off"), std::string::npos) << d.text;
  EXPECT_NE(d.text.find("`mass`"), std::string::npos) << d.text;
  EXPECT_NE(d.text.find("`inertia`"), std::string::npos) << d.text;
  EXPECT_EQ(d.text.find("coulomb"), std::string::npos) << d.text;
}

TEST(Identifiability, AParameterTheResidualsIgnoreIsNamed) {
  // More parameters than residuals: the missing singular value is a zero.
  const ResidualFunction r = [](const std::vector<double>& u) {
    return std::vector<double>{u[0] - 0.5};
  };
  const Identifiability id = local_identifiability(r, {0.5, 0.5}, {"a", "unused"}, 1e-3, 0.05);
  ASSERT_EQ(id.singular_values.size(), 2u);
  EXPECT_NEAR(id.singular_values[0], 1.0, 1e-9);
  EXPECT_EQ(id.singular_values[1], 0.0);
  ASSERT_EQ(id.unseen.size(), 1u);
  EXPECT_EQ(id.unseen[0].text, "`unused` is not seen by the targets");
}

TEST(Identifiability, DirectionsInWords) {
  EXPECT_EQ(describe_direction({0.0, 1.0, 0.1}, {"a", "b", "c"}), "`b` is not seen by the targets");
  EXPECT_EQ(describe_direction({-0.71, 0.70, 0.0}, {"mass", "inertia", "c"}),
            "`mass` and `inertia` trade off (+0.71 mass, -0.70 inertia)");
  EXPECT_EQ(describe_direction({0.6, 0.0, 0.8}, {"a", "b", "c"}),
            "`c` and `a` move together unseen (+0.80 c, +0.60 a)");
}

}  // namespace
}  // namespace rct
