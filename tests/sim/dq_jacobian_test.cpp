// The difference-quotient Jacobian CVODE's BDF method uses (sim/dq_jacobian.hpp) against the
// analytic Jacobian of a nonlinear, non-symmetric function, and its increments.
#include "rct/sim/dq_jacobian.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace rct {
namespace {

constexpr int kN = 4;
using Vec = Eigen::Matrix<double, kN, 1>;
using Mat = Eigen::Matrix<double, kN, kN>;  // column-major, as SUNDIALS' dense matrix

// f(y) = A y + (sin(y0 y1), y2^2, exp(y3), y0 y3): A is not symmetric, so a transposed matrix
// fails.
Vec f(const Vec& y) {
  Mat a;
  a << 1, 2, 0, -1, 0, 3, 1, 0, -2, 0, 1, 4, 0.5, 0, 0, -3;
  return a * y + Vec(std::sin(y[0] * y[1]), y[2] * y[2], std::exp(y[3]), y[0] * y[3]);
}
Mat analytic(const Vec& y) {
  Mat a;
  a << 1, 2, 0, -1, 0, 3, 1, 0, -2, 0, 1, 4, 0.5, 0, 0, -3;
  const double c = std::cos(y[0] * y[1]);
  a(0, 0) += c * y[1];
  a(0, 1) += c * y[0];
  a(1, 2) += 2 * y[2];
  a(2, 3) += std::exp(y[3]);
  a(3, 0) += y[3];
  a(3, 3) += y[0];
  return a;
}

Mat numeric(const Vec& y, const Vec& w, double h, std::array<double, kN>* increments = nullptr) {
  const Vec fy = f(y);
  Vec yt, ft;
  Mat jac;
  int col = 0;
  const auto eval = [&] {
    ft = f(yt);
    if (increments) (*increments)[std::size_t(col)] = (yt - y).cwiseAbs().maxCoeff();
    ++col;
    return 0;
  };
  EXPECT_EQ(
      dq_jacobian(eval, kN, y.data(), fy.data(), w.data(), h, jac.data(), yt.data(), ft.data()), 0);
  return jac;
}

TEST(DqJacobian, MatchesTheAnalyticJacobian) {
  const Vec w = Vec::Constant(1e8);  // error weights 1 / (rtol |y| + atol), as CVODE's
  for (const Vec& y : {Vec(0.3, -1.2, 0.7, 0.1), Vec(2.0, 0.5, -0.4, -1.5)}) {
    const Mat want = analytic(y), got = numeric(y, w, 1e-4);
    EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-6 * want.cwiseAbs().maxCoeff())
        << "got\n"
        << got << "\nwant\n"
        << want;
  }
}

// The increments are CVODE's: sqrt(uround) |y_j| where y_j is large enough, else
// 1000 |h| uround n ||f(y)||_wrms / w_j.
TEST(DqJacobian, UsesCvodesIncrements) {
  const Vec y(1.0, 0.0, -4.0, 0.0), w(1e6, 2e6, 1e6, 4e6);
  const double h = 1e-3, uround = std::numeric_limits<double>::epsilon();
  const Vec fy = f(y);
  const double fnorm = std::sqrt((fy.cwiseProduct(w)).squaredNorm() / kN);
  std::array<double, kN> inc{};
  numeric(y, w, h, &inc);
  const double min_inc = 1000 * h * uround * kN * fnorm;
  for (int j = 0; j < kN; ++j) {
    const double want = std::max(std::sqrt(uround) * std::abs(y[j]), min_inc / w[j]);
    EXPECT_NEAR(inc[std::size_t(j)], want, 1e-3 * want) << "column " << j;
  }
  EXPECT_GT(inc[1], 0.0);  // y_1 = 0 still moves
}

TEST(DqJacobian, PassesBackTheRightHandSidesFailure) {
  const Vec y = Vec::Ones(), w = Vec::Ones(), fy = f(y);
  Vec yt, ft;
  Mat jac;
  EXPECT_EQ(dq_jacobian([] { return 1; }, kN, y.data(), fy.data(), w.data(), 1e-3, jac.data(),
                        yt.data(), ft.data()),
            1);
}

}  // namespace
}  // namespace rct
