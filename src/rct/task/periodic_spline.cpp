#include "rct/task/periodic_spline.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rct {

PeriodicSpline::PeriodicSpline(std::vector<double> t, Eigen::MatrixXd y)
    : t_(std::move(t)), y_(std::move(y)) {
  const int knots = int(t_.size());
  if (knots < 3) throw std::invalid_argument("a periodic spline needs at least 3 knots");
  if (y_.rows() != knots || y_.cols() < 1)
    throw std::invalid_argument("a periodic spline needs one row of values per knot");
  for (int i = 0; i + 1 < knots; ++i)
    if (!(t_[std::size_t(i) + 1] > t_[std::size_t(i)]) || !std::isfinite(t_[std::size_t(i) + 1]))
      throw std::invalid_argument("a periodic spline's knots must increase: knot " +
                                  std::to_string(i + 1));
  if (y_.row(knots - 1) != y_.row(0))
    throw std::invalid_argument("a periodic spline's last row must equal its first");

  const int n = knots - 1;  // intervals, and unknowns M_0..M_{n-1} (M_n = M_0)
  const auto h = [&](int i) {
    const int k = (i % n + n) % n;
    return t_[std::size_t(k) + 1] - t_[std::size_t(k)];
  };
  const auto slope = [&](int i) {
    const int k = (i % n + n) % n;
    return Eigen::RowVectorXd((y_.row(k + 1) - y_.row(k)) / h(k));
  };
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs(n, y_.cols());
  for (int i = 0; i < n; ++i) {
    // Two intervals (n = 2) put both neighbours on one column: the triplets add up.
    entries.emplace_back(i, (i + n - 1) % n, h(i - 1));
    entries.emplace_back(i, i, 2.0 * (h(i - 1) + h(i)));
    entries.emplace_back(i, (i + 1) % n, h(i));
    rhs.row(i) = 6.0 * (slope(i) - slope(i - 1));
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(a);
  if (lu.info() != Eigen::Success)
    throw std::invalid_argument("a periodic spline's system is singular");
  m_.resize(knots, y_.cols());
  // Solved into a matrix of its own: SparseLU's solve written straight into topRows(n) of the
  // taller m_ (columns n + 1 apart) gave a wrong second column here (Eigen 3.4.0).
  const Eigen::MatrixXd m = lu.solve(rhs);
  m_.topRows(n) = m;
  m_.row(n) = m_.row(0);
  if (!m_.allFinite())
    throw std::invalid_argument(
        "a periodic spline's second derivatives overflow (knots too close)");
}

PeriodicSpline::Range PeriodicSpline::range(int c) const {
  Range r{y_(0, c), y_(0, c), 0, 0};
  const auto take = [&](double v, int i) {
    if (v < r.min) r = {v, r.max, i, r.max_interval};
    if (v > r.max) r = {r.min, v, r.min_interval, i};
  };
  for (int i = 0; i + 1 < int(t_.size()); ++i) {
    const double h = t_[std::size_t(i) + 1] - t_[std::size_t(i)];
    const double y0 = y_(i, c), y1 = y_(i + 1, c), m0 = m_(i, c), m1 = m_(i + 1, c);
    take(y1, i);
    // s'(b) = A b^2 + B b + C on b = (t - t_i) / h in [0, 1] (the derivative in evaluate()).
    const double qa = 0.5 * (m1 - m0) * h, qb = m0 * h, qc = (y1 - y0) / h - (2 * m0 + m1) * h / 6;
    double roots[2];
    int n = 0;
    if (qa == 0.0) {
      if (qb != 0.0) roots[n++] = -qc / qb;
    } else if (const double disc = qb * qb - 4 * qa * qc; disc >= 0.0) {
      roots[n++] = (-qb + std::sqrt(disc)) / (2 * qa);
      roots[n++] = (-qb - std::sqrt(disc)) / (2 * qa);
    }
    for (int k = 0; k < n; ++k) {
      const double b = roots[k], a = 1.0 - b;
      if (b > 0.0 && b < 1.0)
        take(a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0, i);
    }
  }
  return r;
}

int PeriodicSpline::interval(double t) const {
  const double p = period();
  double tau = t - t_.front();
  tau -= p * std::floor(tau / p);
  const double at = t_.front() + tau;
  const auto after = std::upper_bound(t_.begin(), t_.end(), at);
  const int i = int(after - t_.begin()) - 1;
  return std::clamp(i, 0, int(t_.size()) - 2);
}

void PeriodicSpline::evaluate(double t, Eigen::Ref<Eigen::VectorXd> s,
                              Eigen::Ref<Eigen::VectorXd> ds,
                              Eigen::Ref<Eigen::VectorXd> dds) const {
  const double p = period();
  double tau = t - t_.front();
  tau -= p * std::floor(tau / p);
  const int i = interval(t);
  const double t0 = t_[std::size_t(i)], h = t_[std::size_t(i) + 1] - t0;
  const double b = std::clamp((t_.front() + tau - t0) / h, 0.0, 1.0), a = 1.0 - b;
  for (int c = 0; c < channels(); ++c) {
    const double y0 = y_(i, c), y1 = y_(i + 1, c), m0 = m_(i, c), m1 = m_(i + 1, c);
    s[c] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    ds[c] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
    dds[c] = a * m0 + b * m1;
  }
}

}  // namespace rct
