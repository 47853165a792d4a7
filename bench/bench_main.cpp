// rct_bench: Google Benchmark figures for the hot paths and the real jobs (not part of ctest).
//   cmake --build --preset release --target rct_bench && build/release/bench/rct_bench
// The whole-job benchmarks (BM_Tune, BM_Reproduce) take seconds each; filter them with
// --benchmark_filter=-'BM_Tune|BM_Reproduce' for the quick figures.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "rct/experiment/reproduce.hpp"
#include "rct/experiment/tuning.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot/puma560.hpp"
#include "rct/sim/closed_loop.hpp"

#ifndef RCT_SOURCE_DIR
#define RCT_SOURCE_DIR "."
#endif

namespace {

const rct::JointVec kQ(0.1, 0.7, -0.4), kQd(0.3, -0.2, 0.5), kTau(1.0, 20.0, 3.0);

// --- plant dynamics -------------------------------------------------------------------------

void BM_MassMatrix_RneColumns(benchmark::State& state) {
  const rct::Chain3 chain = rct::puma560();
  rct::ChainFrames<rct::kJoints> f;
  rct::forward_kinematics(chain, kQ, f);
  for (auto _ : state) benchmark::DoNotOptimize(rct::mass_matrix(chain, f));
}
BENCHMARK(BM_MassMatrix_RneColumns);

void BM_MassMatrix_Prepared(benchmark::State& state) {
  const rct::ChainDynamics<rct::kJoints> dyn(rct::puma560());
  const auto s = dyn.state(kQ);
  for (auto _ : state) benchmark::DoNotOptimize(dyn.mass_matrix(s));
}
BENCHMARK(BM_MassMatrix_Prepared);

void BM_Bias_Prepared(benchmark::State& state) {
  const rct::ChainDynamics<rct::kJoints> dyn(rct::puma560());
  const auto s = dyn.state(kQ);
  for (auto _ : state) benchmark::DoNotOptimize(dyn.bias(s, kQd));
}
BENCHMARK(BM_Bias_Prepared);

// One right-hand side of the plant ODE, as the reference formulation and as the integrator does.
void BM_Rhs_Reference(benchmark::State& state) {
  const rct::Chain3 chain = rct::puma560();
  for (auto _ : state) benchmark::DoNotOptimize(rct::forward_dynamics(chain, kQ, kQd, kTau));
}
BENCHMARK(BM_Rhs_Reference);

void BM_Rhs_Prepared(benchmark::State& state) {
  const rct::ChainDynamics<rct::kJoints> dyn(rct::puma560());
  for (auto _ : state) benchmark::DoNotOptimize(dyn.forward(kQ, kQd, kTau));
}
BENCHMARK(BM_Rhs_Prepared);

// --- network --------------------------------------------------------------------------------

rct::MlpParams layout(int hidden, int outputs) {
  rct::MlpParams p;
  p.inputs = 9;
  p.hidden = hidden;
  p.outputs = outputs;
  p.init_output = 0.1;
  return p;
}

void BM_NetworkForward(benchmark::State& state) {
  rct::Mlp net(layout(int(state.range(0)), int(state.range(1))));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(x).data());
}
BENCHMARK(BM_NetworkForward)->Args({20, 6})->Args({40, 9});

void BM_NetworkLearn(benchmark::State& state) {
  rct::Mlp net(layout(int(state.range(0)), int(state.range(1))));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0);
  const Eigen::VectorXd e = Eigen::VectorXd::Constant(state.range(1), 1e-3);
  net.forward(x);
  for (auto _ : state) {
    net.learn(e, 1e-6, 0.9);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_NetworkLearn)->Args({20, 6})->Args({40, 9});

// --- closed loop ----------------------------------------------------------------------------

// One full 8-s run (two cycles, T = 1 ms): ns per sample, real-time factor and RHS evaluations
// per sample. Per-sample cost = this run's time / 8000; it includes the controller, the network
// (forward and learning) and CVODE to the next sample.
void BM_FullRun(benchmark::State& state, const char* scheme) {
  rct::RunConfig cfg;
  cfg.scheme = scheme;
  long samples = 0, rhs = 0;
  double wall = 0.0;
  for (auto _ : state) {
    const rct::RunResult r = rct::run_closed_loop(cfg);
    samples = r.samples;
    rhs = r.rhs_evaluations;
    wall += r.wall_s;
    benchmark::DoNotOptimize(r.metrics.position.sum_squared());
  }
  const double per_run_s = wall / double(state.iterations());
  state.counters["ns_per_sample"] = per_run_s / double(samples) * 1e9;
  state.counters["realtime_factor"] = double(samples) * cfg.sample_time_s / per_run_s;
  state.counters["rhs_per_sample"] = double(rhs) / double(samples);
}
BENCHMARK_CAPTURE(BM_FullRun, A, "A")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullRun, B, "B")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullRun, C, "C")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullRun, feedforward, "feedforward")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FullRun, uncompensated, "uncompensated")->Unit(benchmark::kMillisecond);

// --- whole jobs -----------------------------------------------------------------------------

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// `rct tune --scheme B --gains high` with the default budget.
void BM_Tune(benchmark::State& state) {
  rct::RunConfig cfg;
  cfg.scheme = "B";
  int evals = 0;
  for (auto _ : state) evals = rct::tune_config(cfg, rct::TunerParams{}).evaluations;
  state.counters["evaluations"] = evals;
}
BENCHMARK(BM_Tune)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// `rct reproduce` without writing files: every configuration of experiments/paper.toml with the
// default budget, on all cores (Arg = jobs). Peak RSS is the process's, so run this benchmark
// alone (--benchmark_filter=BM_Reproduce) for a figure that is the reproduction's own.
void BM_Reproduce(benchmark::State& state) {
  const rct::ExperimentPlan plan =
      rct::load_plan(std::filesystem::path(RCT_SOURCE_DIR) / "experiments" / "paper.toml", {});
  long evals = 0;
  for (auto _ : state) {
    rct::Progress last{};
    rct::run_plan(plan, int(state.range(0)), [&last](const rct::Progress& p) { last = p; });
    evals = last.evaluations;
  }
  state.counters["simulations"] = double(evals);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(BM_Reproduce)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
