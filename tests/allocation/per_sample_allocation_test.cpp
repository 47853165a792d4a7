// No heap allocation inside the per-sample loop. This binary replaces the global operator new to
// count allocations; an observer marks sample 100 and sample 1100 of a real closed-loop run, and
// every allocation between the two marks happened inside the loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rct/sim/closed_loop.hpp"

// GCC pairs the replaced operators' malloc/free with new/delete and warns of a mismatch that is
// not one: every operator below allocates and frees through malloc/free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rct {
namespace {

class AllocationWindow : public SampleObserver {
 public:
  void on_sample(const SampleRecord&) override {
    if (sample_ == kFirst) at_first_ = g_allocations.load();
    if (sample_ == kFirst + kSamples) at_last_ = g_allocations.load();
    ++sample_;
  }
  static constexpr long kFirst = 100, kSamples = 1000;
  long sample_ = 0, at_first_ = -1, at_last_ = -1;
};

class PerSampleLoop : public ::testing::TestWithParam<const char*> {};

TEST_P(PerSampleLoop, AllocatesNothingOverAThousandSamples) {
  RunConfig cfg;
  cfg.scheme = GetParam();
  cfg.cycles = 1;
  cfg.measure_cycle = 1;
  if (cfg.scheme == "ilc") {  // half-second cycles: the window crosses two of ILC's cycle swaps
    cfg.task.period_s = 0.5;
    cfg.cycles = cfg.measure_cycle = 3;
  }
  AllocationWindow w;
  const long before = g_allocations.load();
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_first_, 0);
  ASSERT_GE(w.at_last_, 0);
  // The counter works: setting up a run (network, CVODE, registries) does allocate.
  EXPECT_GT(w.at_first_, before);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0)
      << "allocations in samples " << AllocationWindow::kFirst << ".."
      << AllocationWindow::kFirst + AllocationWindow::kSamples;
}

// Every integrator behind the PlantIntegrator contract, with Scheme B.
class PerSampleLoopIntegrator : public ::testing::TestWithParam<const char*> {};

TEST_P(PerSampleLoopIntegrator, AllocatesNothingOverAThousandSamples) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.cycles = 1;
  cfg.measure_cycle = 1;
  cfg.integrator.method = parse_integrator_method(GetParam());
  AllocationWindow w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_last_, 0);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0) << GetParam();
}

// Every servo option at once (issue 13): quantized, noisy, differenced and filtered measurements,
// a delay, saturation and a payload picked up inside the counted window (at sample 500).
TEST(PerSampleLoopServo, AllocatesNothingWithEveryServoOption) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.cycles = 1;
  cfg.measure_cycle = 1;
  cfg.sensing.encoder_counts = {1000, 800, 1000};
  cfg.sensing.q_noise_rad = 1e-5;
  cfg.sensing.velocity = VelocityEstimate::kFiltered;
  cfg.actuation.delay_samples = 2;
  cfg.actuation.saturate = true;
  cfg.actuation.torque_limit_nm = {60, 120, 60};
  cfg.model_error.payload_kg = 1.0;
  cfg.model_error.payload_at_s = 0.5;
  AllocationWindow w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_last_, 0);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, PerSampleLoopIntegrator,
                         ::testing::Values("adams", "bdf", "dopri", "verner", "rk4", "euler"),
                         [](const auto& i) { return std::string(i.param); });

INSTANTIATE_TEST_SUITE_P(EveryScheme, PerSampleLoop,
                         ::testing::Values("A", "B", "C", "feedforward", "uncompensated", "pid",
                                           "slotine_li", "lewis_nn", "ilc"),
                         [](const auto& i) { return std::string(i.param); });

}  // namespace
}  // namespace rct
