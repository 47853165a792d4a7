#include "rct/calibrate/identifiability.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rct {

std::string describe_direction(const std::vector<double>& v,
                               const std::vector<std::string>& names) {
  std::vector<std::size_t> big;
  for (std::size_t j = 0; j < v.size(); ++j)
    if (std::abs(v[j]) >= 0.25) big.push_back(j);
  std::stable_sort(big.begin(), big.end(),
                   [&](std::size_t a, std::size_t b) { return std::abs(v[a]) > std::abs(v[b]); });
  if (big.empty()) return "no parameter dominates";
  if (big.size() == 1) return "`" + names[big[0]] + "` is not seen by the targets";
  // A sign convention that does not depend on the SVD's: the largest weight positive.
  const double sign = v[big[0]] < 0 ? -1.0 : 1.0;
  bool mixed = false;
  std::string list, weights;
  for (std::size_t k = 0; k < big.size(); ++k) {
    const std::size_t j = big[k];
    mixed = mixed || sign * v[j] < 0;
    list += (k == 0 ? "" : k + 1 == big.size() ? " and " : ", ") + ("`" + names[j] + "`");
    char w[32];
    std::snprintf(w, sizeof w, "%+.2f ", sign * v[j]);
    weights += (k == 0 ? "" : ", ") + std::string(w) + names[j];
  }
  return list + (mixed ? " trade off" : " move together unseen") + " (" + weights + ")";
}

Identifiability local_identifiability(const ResidualFunction& residuals,
                                      const std::vector<double>& u0,
                                      const std::vector<std::string>& names, double step,
                                      double threshold) {
  Identifiability out;
  out.parameters = names;
  const std::size_t n = u0.size();
  if (n == 0) return out;
  std::vector<std::vector<double>> columns(n);
  std::size_t m = 0;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<double> up = u0, down = u0;
    const bool room_up = u0[j] + step <= 1.0, room_down = u0[j] - step >= 0.0;
    up[j] = room_up ? u0[j] + step : u0[j];
    down[j] = room_down ? u0[j] - step : u0[j];
    const std::vector<double> ru = residuals(up), rd = residuals(down);
    m = ru.size();
    const double h = up[j] - down[j];
    columns[j].resize(m);
    for (std::size_t i = 0; i < m; ++i) columns[j][i] = h > 0 ? (ru[i] - rd[i]) / h : 0.0;
  }
  Eigen::MatrixXd J(m, n);
  out.jacobian.assign(m, std::vector<double>(n));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < n; ++j)
      J(Eigen::Index(i), Eigen::Index(j)) = out.jacobian[i][j] = columns[j][i];
  // Full V: with fewer residuals than parameters the missing singular values are zeros.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  for (std::size_t k = 0; k < n; ++k) {
    const double sv = Eigen::Index(k) < s.size() ? s(Eigen::Index(k)) : 0.0;
    out.singular_values.push_back(sv);
    if (sv >= threshold) {
      ++out.rank;
      continue;
    }
    UnseenDirection d;
    d.singular_value = sv;
    for (std::size_t j = 0; j < n; ++j) d.direction.push_back(V(Eigen::Index(j), Eigen::Index(k)));
    d.text = describe_direction(d.direction, names);
    out.unseen.push_back(d);
  }
  return out;
}

}  // namespace rct
