// The periodic cubic spline: through its knots, C² everywhere and across the cycle, a hand-solved
// three-knot case, and fourth-order convergence to a smooth periodic function.
#include "rct/task/periodic_spline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rct {
namespace {

struct At {
  double s, ds, dds;
};
At at(const PeriodicSpline& p, double t, int channel = 0) {
  Eigen::VectorXd s(p.channels()), ds(p.channels()), dds(p.channels());
  p.evaluate(t, s, ds, dds);
  return {s[channel], ds[channel], dds[channel]};
}

// Uneven knots on [0, 3] and two channels, closed.
PeriodicSpline uneven() {
  const std::vector<double> t{0.0, 0.2, 0.7, 1.1, 1.8, 2.1, 2.6, 3.0};
  Eigen::MatrixXd y(8, 2);
  y << 0.1, -1.0, 0.9, 0.5, 0.3, 2.0, -0.4, 1.0, 0.2, -0.3, 1.5, 0.0, 0.6, 0.7, 0.1, -1.0;
  return PeriodicSpline(t, y);
}

TEST(PeriodicSpline, PassesThroughEveryKnotAndRepeats) {
  const PeriodicSpline p = uneven();
  EXPECT_EQ(p.period(), 3.0);
  for (std::size_t i = 0; i < p.knots().size(); ++i)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(at(p, p.knots()[i], c).s, p.values()(Eigen::Index(i), c), 1e-15);
  for (const double t : {0.05, 0.9, 2.95})
    for (const double cycles : {-2.0, 1.0, 7.0}) {
      const At a = at(p, t), b = at(p, t + cycles * 3.0);
      EXPECT_NEAR(a.s, b.s, 1e-13);
      EXPECT_NEAR(a.ds, b.ds, 1e-12);
      EXPECT_NEAR(a.dds, b.dds, 1e-11);
    }
}

// Left and right of every knot, and of the cycle's end against its start, s, s' and s'' agree to
// what the next derivative moves them in 2 eps (|s'| < 10, |s''| < 60, |s'''| < 400 here), on
// every channel: a kink (s' jumping by 0.1) would show.
TEST(PeriodicSpline, IsTwiceContinuousAtEveryKnotAndAcrossTheCycle) {
  const PeriodicSpline p = uneven();
  const double eps = 1e-9;
  for (std::size_t i = 0; i < p.knots().size(); ++i) {
    const double t = p.knots()[i];
    for (int c = 0; c < 2; ++c) {
      const At l = at(p, t - eps, c), r = at(p, t + eps, c);
      EXPECT_NEAR(l.s, r.s, 1e-7) << "knot " << i << ", channel " << c;
      EXPECT_NEAR(l.ds, r.ds, 1e-6) << "knot " << i << ", channel " << c;
      EXPECT_NEAR(l.dds, r.dds, 1e-5) << "knot " << i << ", channel " << c;
    }
  }
  const At end = at(p, 3.0 - eps), start = at(p, eps);
  EXPECT_NEAR(end.s, start.s, 1e-7);
  EXPECT_NEAR(end.ds, start.ds, 1e-6);
  EXPECT_NEAR(end.dds, start.dds, 1e-5);
}

TEST(PeriodicSpline, ItsDerivativesAreThoseOfItsValues) {
  const PeriodicSpline p = uneven();
  const double h = 1e-5;
  for (const double t : {0.1, 0.45, 1.3, 2.0, 2.8}) {
    const At a = at(p, t), l = at(p, t - h), r = at(p, t + h);
    EXPECT_NEAR(a.ds, (r.s - l.s) / (2 * h), 1e-8);
    EXPECT_NEAR(a.dds, (r.ds - l.ds) / (2 * h), 1e-7);
  }
}

// t = 0, 1, 2 with y = 0, 1, 0: the system is 4 M0 + 2 M1 = 12, 2 M0 + 4 M1 = -12 (by hand from
// the header's equation), so M0 = 6, M1 = -6; s(0.5) = 0.5 + ((1/8 - 1/2) 6 - (1/8 - 1/2) 6)/6.
TEST(PeriodicSpline, MatchesTheThreeKnotCaseSolvedByHand) {
  Eigen::MatrixXd y(3, 1);
  y << 0.0, 1.0, 0.0;
  const PeriodicSpline p({0.0, 1.0, 2.0}, y);
  EXPECT_NEAR(at(p, 0.0).dds, 6.0, 1e-14);
  EXPECT_NEAR(at(p, 1.0).dds, -6.0, 1e-14);
  EXPECT_NEAR(at(p, 0.5).s, 0.5, 1e-15);
  EXPECT_NEAR(at(p, 0.0).ds, 0.0, 1e-14);  // symmetric about t = 0
  EXPECT_NEAR(at(p, 0.5).ds, 1.0 + ((1.0 - 0.75) * 6.0 + (0.75 - 1.0) * -6.0) / 6.0, 1e-14);
}

// s''(t_i) = M_i against the cyclic system of the header solved independently, densely, by numpy
// (numpy.linalg.solve on the same equations for uneven()'s knots; every wrap-around entry used).
TEST(PeriodicSpline, ItsSecondDerivativesAreTheCyclicSystemsSolution) {
  const PeriodicSpline p = uneven();
  const double m[2][7] = {{30.2134535724318, -28.6572123013799, 5.75481301489104, 1.67485680971522,
                           13.7946385078961, -26.3484464181664, 2.43824543339471},
                          {76.1843736465969, -26.051966614042, -11.5282429393213, 1.94205149449832,
                           5.99418106425011, 12.6501965606937, -39.2771376327698}};
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(at(p, p.knots()[std::size_t(i)], c).dds, m[c][i], 1e-12) << c << ", " << i;
}

TEST(PeriodicSpline, ItsRangeIsTheExtremesOfADenseSampling) {
  const PeriodicSpline p = uneven();
  for (int c = 0; c < 2; ++c) {
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k <= 300000; ++k) {
      const double v = at(p, 3.0 * k / 300000, c).s;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const PeriodicSpline::Range r = p.range(c);
    EXPECT_NEAR(r.min, lo, 1e-9);
    EXPECT_NEAR(r.max, hi, 1e-9);
    EXPECT_LE(r.min, lo);  // exact extremes: no sample beyond them
    EXPECT_GE(r.max, hi);
    EXPECT_LT(r.min, p.values().col(c).minCoeff());  // the spline overshoots these rows
  }
}

TEST(PeriodicSpline, HoldsAConstantExactly) {
  Eigen::MatrixXd y = Eigen::MatrixXd::Constant(5, 1, 0.7);
  const PeriodicSpline p({0.0, 0.3, 1.0, 1.2, 2.0}, y);
  for (const double t : {0.0, 0.15, 0.99, 1.7}) {
    EXPECT_EQ(at(p, t).s, 0.7);
    EXPECT_EQ(at(p, t).ds, 0.0);
    EXPECT_EQ(at(p, t).dds, 0.0);
  }
}

// On f(t) = sin(2 pi t) + 0.3 cos(4 pi t) at n even knots, the spline's error is O(h^4), its first
// derivative's O(h^3): halving h divides them by about 16 and 8.
TEST(PeriodicSpline, ConvergesAtFourthOrderToASmoothPeriodicFunction) {
  const double w = 2.0 * std::numbers::pi;
  const auto f = [&](double t) { return std::sin(w * t) + 0.3 * std::cos(2 * w * t); };
  const auto df = [&](double t) { return w * std::cos(w * t) - 0.6 * w * std::sin(2 * w * t); };
  const auto errors = [&](int n) {
    std::vector<double> t(std::size_t(n) + 1);
    Eigen::MatrixXd y(n + 1, 1);
    for (int i = 0; i <= n; ++i) {
      t[std::size_t(i)] = double(i) / n;
      y(i, 0) = f(t[std::size_t(i)]);
    }
    y(n, 0) = y(0, 0);
    const PeriodicSpline p(t, y);
    double e = 0.0, de = 0.0;
    for (int k = 0; k < 997; ++k) {
      const double x = k / 997.0;
      e = std::max(e, std::abs(at(p, x).s - f(x)));
      de = std::max(de, std::abs(at(p, x).ds - df(x)));
    }
    return std::pair{e, de};
  };
  const auto [e32, de32] = errors(32);
  const auto [e64, de64] = errors(64);
  EXPECT_LT(e32, 1e-4);
  EXPECT_NEAR(e32 / e64, 16.0, 3.0);
  EXPECT_NEAR(de32 / de64, 8.0, 2.0);
}

TEST(PeriodicSpline, RefusesTooFewKnotsTimesNotIncreasingAndAnOpenPath) {
  Eigen::MatrixXd two(2, 1), three(3, 1), open(3, 1);
  two << 0.0, 0.0;
  three << 0.0, 1.0, 0.0;
  open << 0.0, 1.0, 0.5;
  EXPECT_THROW(PeriodicSpline({0.0, 1.0}, two), std::invalid_argument);
  EXPECT_THROW(PeriodicSpline({0.0, 1.0, 1.0}, three), std::invalid_argument);
  EXPECT_THROW(PeriodicSpline({0.0, 2.0, 1.0}, three), std::invalid_argument);
  EXPECT_THROW(PeriodicSpline({0.0, 1.0, 2.0}, open), std::invalid_argument);
  EXPECT_THROW(PeriodicSpline({0.0, 1.0, 2.0}, Eigen::MatrixXd(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace rct
