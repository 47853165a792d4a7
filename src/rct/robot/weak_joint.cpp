#include "rct/robot/weak_joint.hpp"

#include <cmath>

namespace rct {

int weak_joint(const Eigen::Ref<const Eigen::MatrixXd>& d, double relative) {
  const int n = int(d.rows());
  const double floor = relative * d.diagonal().cwiseAbs().maxCoeff();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    double pivot = d(j, j);
    for (int k = 0; k < j; ++k) pivot -= l(j, k) * l(j, k);
    if (!(pivot > floor)) return j;  // NaN included
    l(j, j) = std::sqrt(pivot);
    for (int i = j + 1; i < n; ++i) {
      double s = d(i, j);
      for (int k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / l(j, j);
    }
  }
  return -1;
}

}  // namespace rct
