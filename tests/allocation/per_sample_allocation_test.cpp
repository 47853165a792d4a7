// No heap allocation inside the per-sample loop. This binary counts every allocation the process
// makes, through operator new and through the C allocator (Eigen's dynamic matrices, SUNDIALS and
// NLopt call malloc directly); an observer marks sample 100 and sample 1100 of a real closed-loop
// run, and every allocation between the two marks happened inside the loop.
//
// Counting the C allocator: in a plain build this executable defines malloc, calloc, realloc,
// posix_memalign, aligned_alloc, memalign, valloc and pvalloc, which the dynamic linker binds for
// every shared library too, and forwards them to glibc's own entry points (__libc_*); libstdc++'s
// operator new allocates through malloc, so it is counted there. Under AddressSanitizer the
// sanitizer owns malloc, so the count comes from its allocation hook, which sees operator new as
// well.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/sim/integrator_method.hpp"
#include "shipped_arm_tasks.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define RCT_ALLOC_TEST_ASAN 1
#elif defined(__has_feature)  // Clang
#if __has_feature(address_sanitizer)
#define RCT_ALLOC_TEST_ASAN 1
#endif
#endif

#if defined(RCT_ALLOC_TEST_ASAN)
// From compiler-rt's sanitizer/allocator_interface.h, which GCC's libsanitizer implements but
// does not install.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void count_malloc(const volatile void*, std::size_t) { ++g_allocations; }
void ignore_free(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(count_malloc, ignore_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  ++g_allocations;
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  ++g_allocations;
  return __libc_memalign(alignment, n);
}
void* valloc(std::size_t n) {
  ++g_allocations;
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  ++g_allocations;
  return __libc_pvalloc(n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  ++g_allocations;
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  ++g_allocations;
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}  // extern "C"
#endif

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

// Keeps the optimiser from removing an allocation whose result is unused.
void escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

// The counter itself: every way of allocating that the loop's code could use is counted.
TEST(AllocationCounter, CountsEveryAllocator) {
  const auto counted = [](auto&& allocate) {
    const long before = g_allocations.load();
    allocate();
    return g_allocations.load() - before;
  };
  EXPECT_GE(counted([] {
              auto* p = new double[8];
              escape(p);
              delete[] p;
            }),
            1);
  EXPECT_GE(counted([] {
              void* p = std::malloc(64);
              escape(p);
              std::free(p);
            }),
            1);
  EXPECT_GE(counted([] {
              void* p = std::calloc(8, 8);
              escape(p);
              std::free(p);
            }),
            1);
  EXPECT_GE(counted([] {
              void* p = std::malloc(8);
              escape(p);
              p = std::realloc(p, 4096);
              escape(p);
              std::free(p);
            }),
            2);
  EXPECT_GE(counted([] {
              void* p = nullptr;
              ASSERT_EQ(posix_memalign(&p, 64, 256), 0);
              escape(p);
              std::free(p);
            }),
            1);
  EXPECT_GE(counted([] {
              void* p = std::aligned_alloc(64, 256);
              escape(p);
              std::free(p);
            }),
            1);
  EXPECT_GE(counted([] {
              Eigen::VectorXd v = Eigen::VectorXd::Ones(16);
              escape(v.data());
            }),
            1);
}

// The window sees an allocation made inside the loop: an observer that builds one VectorXd per
// sample (the regression the test exists to catch) is counted once per sample.
class AllocatingObserver : public AllocationWindow {
 public:
  void on_sample(const SampleRecord& s) override {
    Eigen::VectorXd v = Eigen::VectorXd::Constant(6, s.t_s);
    escape(v.data());
    AllocationWindow::on_sample(s);
  }
};

TEST(AllocationCounter, SeesAVectorXdMadeEverySample) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.cycles = cfg.measure_cycle = 1;
  AllocatingObserver w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_GE(w.at_last_ - w.at_first_, AllocationWindow::kSamples);
}

class PerSampleLoop : public ::testing::TestWithParam<std::string> {};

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

// The same loop on the shipped arms of 2, 6 and 7 joints, every scheme.
class PerSampleLoopOfAnyArm
    : public ::testing::TestWithParam<std::tuple<test::ArmCase, std::string>> {};

TEST_P(PerSampleLoopOfAnyArm, AllocatesNothingOverAThousandSamples) {
  RunConfig cfg = test::on_arm(std::get<0>(GetParam()));
  cfg.scheme = std::get<1>(GetParam());
  cfg.cycles = cfg.measure_cycle = 1;
  if (cfg.scheme == "ilc") {  // as above
    cfg.task.period_s = 0.5;
    cfg.cycles = cfg.measure_cycle = 3;
  }
  AllocationWindow w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_first_, 0);
  ASSERT_GE(w.at_last_, 0);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0);
}

// Every integrator behind the PlantIntegrator contract, with Scheme B.
class PerSampleLoopIntegrator : public ::testing::TestWithParam<std::string> {};

TEST_P(PerSampleLoopIntegrator, AllocatesNothingOverAThousandSamples) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.cycles = 1;
  cfg.measure_cycle = 1;
  cfg.integrator.method = GetParam();
  AllocationWindow w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_last_, 0);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0) << GetParam();
}

// The plant of an arm of any joint count (2, 3, 6 and 7: the shipped arms), through every
// integrator: a thousand advances allocate nothing.
class PlantOfAnyArm : public ::testing::TestWithParam<std::string> {};

TEST_P(PlantOfAnyArm, AdvancesAThousandSamplesWithoutAllocating) {
  const ArmDescription arm =
      robot_description(std::string(RCT_SOURCE_DIR) + "/robots/" + GetParam());
  with_chain(arm, [&](const auto& chain) {
    const ArmDynamics dynamics(chain, DynamicsForm::kRne);
    const int n = dynamics.joints();
    for (const auto* entry : integrator_methods().entries()) {
      IntegratorParams p;
      p.method = entry->name;
      const JointVec q0 = JointVec::Constant(n, 0.3), qd0 = JointVec::Constant(n, -0.2);
      JointVec tau = JointVec::Zero(n);
      const auto plant = make_plant_integrator(dynamics, p, q0, qd0, 0.0);
      long first = -1;
      for (int k = 1; k <= 1100; ++k) {
        if (k == 100) first = g_allocations.load();
        tau[k % n] = 0.5 * std::sin(0.01 * k);  // a torque that changes every sample
        ASSERT_TRUE(plant->advance(tau, k * 1e-3)) << entry->name << ": " << plant->error();
      }
      EXPECT_EQ(g_allocations.load() - first, 0) << GetParam() << ", " << entry->name;
    }
  });
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, PlantOfAnyArm,
                         ::testing::Values("planar2.toml", "puma560-3.toml", "puma560.toml",
                                           "panda.toml"),
                         [](const auto& i) {
                           std::string s = i.param;
                           s = s.substr(0, s.find('.'));
                           for (char& c : s)
                             if (c == '-') c = '_';
                           return s;
                         });

// Every servo option at once: quantized, noisy, differenced and filtered measurements,
// a delay, saturation and a payload picked up inside the counted window (at sample 500).
TEST(PerSampleLoopServo, AllocatesNothingWithEveryServoOption) {
  RunConfig cfg;
  cfg.scheme = "B";
  cfg.cycles = 1;
  cfg.measure_cycle = 1;
  cfg.sensing.encoder_counts = Vec3(1000, 800, 1000);
  cfg.sensing.q_noise_rad = 1e-5;
  cfg.sensing.velocity = VelocityEstimate::kFiltered;
  cfg.actuation.delay_samples = 2;
  cfg.actuation.saturate = true;
  cfg.actuation.torque_limit_nm = Vec3(60, 120, 60);
  cfg.model_error.payload_kg = 1.0;
  cfg.model_error.payload_at_s = 0.5;
  AllocationWindow w;
  const RunResult r = run_closed_loop(cfg, &w);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_GE(w.at_last_, 0);
  EXPECT_EQ(w.at_last_ - w.at_first_, 0);
}

// Every registered member of each family (gtest reads the registries when main starts, after
// every registration).
template <class Registry>
std::vector<std::string> names(const Registry& r) {
  std::vector<std::string> v;
  for (const auto* e : r.entries()) v.push_back(e->name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, PerSampleLoopIntegrator,
                         ::testing::ValuesIn(names(integrator_methods())),
                         [](const auto& i) { return i.param; });

INSTANTIATE_TEST_SUITE_P(EveryScheme, PerSampleLoop, ::testing::ValuesIn(names(schemes())),
                         [](const auto& i) { return i.param; });

INSTANTIATE_TEST_SUITE_P(EveryScheme, PerSampleLoopOfAnyArm,
                         ::testing::Combine(::testing::ValuesIn(test::shipped_arm_cases()),
                                            ::testing::ValuesIn(names(schemes()))),
                         [](const auto& i) {
                           return test::arm_name(std::get<0>(i.param)) + "_" + std::get<1>(i.param);
                         });

}  // namespace
}  // namespace rct
