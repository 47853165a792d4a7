// Helpers shared by the tests.
#pragma once

#include <random>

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

}  // namespace rct::test
