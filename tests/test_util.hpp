// Helpers shared by the tests.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "rct/types.hpp"

namespace rct::test {

/// Uniform random joint vector in [-scale, scale]^N from a seeded generator.
template <int N = kJoints>
VecN<N> random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VecN<N> v;
  for (int i = 0; i < N; ++i) v[i] = u(rng);
  return v;
}

/// One classic RK4 step of q'' = acc(q, qd) with step h: an integrator independent of CVODE.
template <class Acc>
void rk4_step(const Acc& acc, JointVec& q, JointVec& qd, double h) {
  const JointVec k1q = qd, k1v = acc(q, qd);
  const JointVec k2q = qd + 0.5 * h * k1v, k2v = acc(JointVec(q + 0.5 * h * k1q), k2q);
  const JointVec k3q = qd + 0.5 * h * k2v, k3v = acc(JointVec(q + 0.5 * h * k2q), k3q);
  const JointVec k4q = qd + h * k3v, k4v = acc(JointVec(q + h * k3q), k4q);
  q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
  qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

/// A new, empty directory of its own under the system's temporary directory,
/// rct-<name>-XXXXXX (mkdtemp), removed with everything in it when the object goes. Two build
/// trees tested at once, or one test run twice in parallel, never share one.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    std::string pattern = (std::filesystem::temp_directory_path() / ("rct-" + name + "-XXXXXX"));
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;
    if (!path_.empty()) std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(ScratchDir&& o) noexcept : path_(std::exchange(o.path_, {})) {}
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }

 private:
  std::filesystem::path path_;
};

}  // namespace rct::test
