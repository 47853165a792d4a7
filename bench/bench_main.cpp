// rct_bench: Google Benchmark figures for the hot paths (not part of ctest).
#include <benchmark/benchmark.h>

#include "rct/robot/dynamics.hpp"
#include "rct/robot/puma560.hpp"

namespace {

void BM_MassMatrix(benchmark::State& state) {
  const rct::Chain3 chain = rct::puma560();
  rct::ChainFrames<rct::kJoints> f;
  rct::forward_kinematics(chain, rct::JointVec(0.1, 0.7, -0.4), f);
  for (auto _ : state) benchmark::DoNotOptimize(rct::mass_matrix(chain, f));
}
BENCHMARK(BM_MassMatrix);

void BM_ForwardDynamics(benchmark::State& state) {
  const rct::Chain3 chain = rct::puma560();
  const rct::JointVec q(0.1, 0.7, -0.4), qd(0.3, -0.2, 0.5), tau(1.0, 20.0, 3.0);
  for (auto _ : state) benchmark::DoNotOptimize(rct::forward_dynamics(chain, q, qd, tau));
}
BENCHMARK(BM_ForwardDynamics);

}  // namespace

BENCHMARK_MAIN();
