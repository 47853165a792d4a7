// One contract for every registered integration method (sim/integrator_method.hpp), run over the
// whole family as tests/schemes/contract_test.cpp runs every scheme: a new member is held to it by
// its registration alone. (Per-sample allocation, the family's other shared test, counts malloc for
// the whole process and lives in tests/allocation/.)
//  - Reference bits: a short Scheme B run gives the bits in tests/data/integrator_reference.csv
//    (E_p, E_v, E_c sums of squares, right-hand sides, steps), and a rerun gives them again.
//  - Accuracy as declared: accurate() is true exactly when the uncompensated measures agree with
//    the reference run to the accuracy rule's 1e-6.
//  - Reset: reset_state puts the plant where a fresh integrator would start (to the bit for the
//    fixed-step methods and CVODE, to its tolerances for ERKStep, which keeps its last step).
//  - Time, counts, the plant swap, a failed advance and a cancellation mid-run behave as the
//    contract says.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/sim/integrator_method.hpp"
#include "sim/accuracy_reference.hpp"

#ifndef RCT_TEST_DATA_DIR
#error "RCT_TEST_DATA_DIR must be defined"
#endif

namespace rct {
namespace {

std::vector<std::string> method_names() {
  std::vector<std::string> v;
  for (const auto* e : integrator_methods().entries()) v.push_back(e->name);
  return v;
}

class IntegratorContract : public ::testing::TestWithParam<std::string> {
 protected:
  IntegratorParams params() const {
    IntegratorParams p;
    p.method = GetParam();
    return p;
  }
};

RunConfig short_run(const std::string& method, const std::string& scheme) {
  RunConfig c;
  c.scheme = scheme;
  c.cycles = 1;
  c.measure_cycle = 1;
  c.task.period_s = 2.0;  // half the paper's circle's period: one cycle, 2000 samples
  set_parameter(c, "integrator.method", method);
  return c;
}

std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

// method -> the rest of its line in the reference file.
std::map<std::string, std::string> reference_lines() {
  std::ifstream in(std::string(RCT_TEST_DATA_DIR) + "/integrator_reference.csv");
  std::map<std::string, std::string> lines;
  std::string line;
  std::getline(in, line);
  if (line !=
      "method,position_sum_squared,velocity_sum_squared,cartesian_sum_squared,"
      "rhs_evaluations,steps")
    throw std::runtime_error("tests/data/integrator_reference.csv: not read, or another header");
  while (std::getline(in, line))
    if (const auto comma = line.find(','); comma != std::string::npos)
      lines[line.substr(0, comma)] = line.substr(comma + 1);
  return lines;
}

std::string fingerprint(const RunResult& r) {
  return hex(r.metrics.position.sum_squared()) + "," + hex(r.metrics.velocity.sum_squared()) + "," +
         hex(r.metrics.cartesian.sum_squared()) + "," + std::to_string(r.rhs_evaluations) + "," +
         std::to_string(r.integrator_steps);
}

TEST_P(IntegratorContract, GivesItsReferenceBitsAndTheSameOnARerun) {
  const RunConfig c = short_run(GetParam(), "B");
  const RunResult a = run_closed_loop(c);
  const RunResult b = run_closed_loop(c);
  ASSERT_FALSE(a.diverged) << a.message;
  EXPECT_EQ(fingerprint(a), fingerprint(b));
  const auto lines = reference_lines();
  const auto it = lines.find(GetParam());
  ASSERT_NE(it, lines.end()) << "no reference line; a new member adds: " << GetParam() << ","
                             << fingerprint(a);
  EXPECT_EQ(fingerprint(a), it->second) << "now: " << GetParam() << "," << fingerprint(a);
}

TEST_P(IntegratorContract, MeetsTheAccuracyRuleExactlyWhenItSaysSo) {
  static const RunResult reference = run_closed_loop(test::accuracy_rule_reference());
  RunConfig c = test::accuracy_rule_run();
  set_parameter(c, "integrator.method", GetParam());
  const RunResult e = run_closed_loop(c);
  ASSERT_FALSE(reference.diverged || e.diverged);
  const double deviation = test::accuracy_deviation(e, reference);
  EXPECT_EQ(deviation <= 1e-6, integrator_method(GetParam())->accurate())
      << GetParam() << ": largest relative deviation " << deviation;
}

TEST_P(IntegratorContract, AResetStartsWhereAFreshIntegratorWould) {
  const ArmDynamics arm(puma560());
  const JointVec q0 = Vec3(0.3, -0.4, 2.9), qd0 = Vec3(0.2, -0.1, 0.3), tau = Vec3(5.0, -20.0, 3.0);
  const auto used = make_plant_integrator(arm, params(), q0, qd0, 0.0);
  for (int k = 1; k <= 5; ++k) ASSERT_TRUE(used->advance(tau * k, k * 1e-3)) << used->error();
  used->reset_state(q0, qd0);
  EXPECT_EQ(used->q(), q0);
  EXPECT_EQ(used->qd(), qd0);
  const auto fresh = make_plant_integrator(arm, params(), q0, qd0, 5e-3);
  // A fixed-step method keeps nothing across samples: the same bits. An adaptive one may keep its
  // step size (ERKStep starts from the step it used last): the same state to its tolerances.
  const IntegratorParams p = params();
  const bool adaptive = integrator_method(GetParam())->adaptive();
  for (int k = 6; k <= 8; ++k) {
    ASSERT_TRUE(used->advance(tau, k * 1e-3)) << used->error();
    ASSERT_TRUE(fresh->advance(tau, k * 1e-3)) << fresh->error();
    for (int i = 0; i < kJoints; ++i) {
      const double q_tol = adaptive ? 10 * (p.rtol * std::abs(fresh->q()[i]) + p.atol_q_rad) : 0;
      const double qd_tol =
          adaptive ? 10 * (p.rtol * std::abs(fresh->qd()[i]) + p.atol_qd_rad_s) : 0;
      EXPECT_LE(std::abs(used->q()[i] - fresh->q()[i]), q_tol) << "sample " << k << " q" << i;
      EXPECT_LE(std::abs(used->qd()[i] - fresh->qd()[i]), qd_tol) << "sample " << k << " qd" << i;
    }
  }
  if (!adaptive || GetParam() == "adams" || GetParam() == "bdf") {
    // CVODE restarts with its first step as at the start, so a reset is a fresh start to the bit.
    EXPECT_EQ(used->q(), fresh->q());
    EXPECT_EQ(used->qd(), fresh->qd());
  }
}

TEST_P(IntegratorContract, ReachesEachSampleExactlyAndCountsItsWork) {
  const auto p = make_plant_integrator(ArmDynamics(puma560()), params(), Vec3(0.3, -0.4, 2.9),
                                       JointVec::Zero(kJoints), 0.0);
  long rhs = 0, steps = 0;
  for (int k = 1; k <= 20; ++k) {
    const double t = k * 1e-3;
    ASSERT_TRUE(p->advance(Vec3(1.0, 2.0, 3.0), t)) << p->error();
    EXPECT_EQ(p->time(), t);
    EXPECT_GT(p->rhs_evaluations(), rhs);
    EXPECT_GT(p->steps(), steps);
    rhs = p->rhs_evaluations();
    steps = p->steps();
  }
  EXPECT_TRUE(p->error().empty());
}

TEST_P(IntegratorContract, ASwappedPlantTakesEffectAtTheNextAdvance) {
  const JointVec q0 = Vec3(0.3, -0.4, 2.9), tau = Vec3(5.0, -20.0, 3.0);
  Chain3 heavy = puma560();
  heavy.links[2].mass_kg *= 3.0;
  const auto same =
      make_plant_integrator(ArmDynamics(puma560()), params(), q0, JointVec::Zero(kJoints), 0);
  const auto swapped =
      make_plant_integrator(ArmDynamics(puma560()), params(), q0, JointVec::Zero(kJoints), 0);
  ASSERT_TRUE(same->advance(tau, 1e-3));
  ASSERT_TRUE(swapped->advance(tau, 1e-3));
  EXPECT_EQ(same->q(), swapped->q());
  swapped->set_plant(ArmDynamics(heavy));
  ASSERT_TRUE(same->advance(tau, 2e-3));
  ASSERT_TRUE(swapped->advance(tau, 2e-3));
  EXPECT_GT((same->qd() - swapped->qd()).norm(), 1e-6);
}

TEST_P(IntegratorContract, ANonFiniteTorqueFailsTheAdvanceWithoutThrowing) {
  const auto p = make_plant_integrator(ArmDynamics(puma560()), params(), Vec3(0.3, -0.4, 2.9),
                                       JointVec::Zero(kJoints), 0.0);
  bool ok = true;
  EXPECT_NO_THROW(ok = p->advance(Vec3(1.0, std::nan(""), 3.0), 1e-3));
  EXPECT_FALSE(ok);
}

// Cancelled mid-run (the flag set at sample 300, as Ctrl-C would): the run stops at the loop's
// next look (every 256 samples, so at 512), having advanced the plant that far.
struct CancelAt final : SampleObserver {
  std::atomic<bool>* flag;
  long seen = 0;
  explicit CancelAt(std::atomic<bool>* f) : flag(f) {}
  void on_sample(const SampleRecord&) override {
    if (++seen == 300) flag->store(true);
  }
};

TEST_P(IntegratorContract, ARunCancelledMidWayStopsWithRunCancelled) {
  std::atomic<bool> flag{false};
  const CancelScope scope(&flag);
  CancelAt observer(&flag);
  EXPECT_THROW(run_closed_loop(short_run(GetParam(), "B"), &observer), RunCancelled);
  EXPECT_EQ(observer.seen, 512);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, IntegratorContract, ::testing::ValuesIn(method_names()),
                         [](const auto& i) { return i.param; });

TEST(IntegratorFamily, HoldsTheShippedMethodsAndRefusesAnUnknownName) {
  EXPECT_EQ(integrator_methods().names_joined(), "adams, bdf, dopri, euler, rk4, rk4x2, verner");
  try {
    integrator_method("rk5");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "integrator method 'rk5' is not one of: adams, bdf, dopri, euler, rk4, rk4x2, "
                 "verner");
  }
  RunConfig c;
  EXPECT_THROW(set_parameter(c, "integrator.method", "rk5"), ConfigError);
}

}  // namespace
}  // namespace rct
