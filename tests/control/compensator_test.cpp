// The Compensator contract (schemes/compensator.hpp): a scheme without a network registers one
// file and one line, and the loop drives it as it drives the paper's network schemes — learn()
// from the second sample on, with the measured error of that sample, compensate() every sample
// that computes a torque, and its compensation enters the control law.
#include "rct/control/compensator.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/schemes/network_compensator.hpp"

namespace rct {
namespace {

/// Records what the loop shows it and adds a constant torque.
struct Probe final : Compensator {
  static inline std::vector<long> learned, compensated;
  static inline std::vector<JointVec> errors;
  void learn(const SampleView& s) override {
    learned.push_back(s.k);
    errors.push_back(s.err.e);
  }
  void compensate(const SampleView& s, Compensation& c) override {
    compensated.push_back(s.k);
    c.phi_tau = Vec3(1.0, -2.0, 0.5);
  }
};

struct ProbeScheme : Scheme {
  std::unique_ptr<Compensator> make_compensator(const SchemeContext&) const override {
    return std::make_unique<Probe>();
  }
};
RCT_REGISTER_SCHEME(ProbeScheme, "test-probe", "test only: a constant torque offset");

struct Torques : SampleObserver {
  std::vector<JointVec> tau, err;
  void on_sample(const SampleRecord& r) override {
    tau.push_back(r.tau);
    err.push_back(r.ref->q - r.q);
  }
};

RunConfig short_run(const char* scheme) {
  RunConfig c;
  c.scheme = scheme;
  c.cycles = 1;
  c.measure_cycle = 1;
  c.task.period_s = 0.5;
  return c;
}

TEST(Compensator, TheLoopDrivesARegisteredCompensatorWithoutANetwork) {
  Probe::learned.clear();
  Probe::compensated.clear();
  Probe::errors.clear();
  Torques with, without;
  const RunResult r = run_closed_loop(short_run("test-probe"), &with);
  ASSERT_FALSE(r.diverged);
  const long n = r.samples;  // samples that computed a torque: k = 0 .. n - 1
  ASSERT_EQ(long(Probe::compensated.size()), n);
  for (long k = 0; k < n; ++k) EXPECT_EQ(Probe::compensated[std::size_t(k)], k);
  // learn() from k = 1 through the final sample (it learns from the last torque's error too).
  ASSERT_EQ(long(Probe::learned.size()), n);
  for (long k = 1; k <= n; ++k) EXPECT_EQ(Probe::learned[std::size_t(k - 1)], k);
  // It sees the measured error of its sample (ideal sensing: the true one).
  for (std::size_t i = 0; i < Probe::errors.size(); ++i)
    EXPECT_EQ(Probe::errors[i], with.err[i + 1]);
  // Its compensation enters the law: at k = 0 the state is the same with and without it.
  run_closed_loop(short_run("uncompensated"), &without);
  EXPECT_EQ(with.tau[0] - without.tau[0], Vec3(1.0, -2.0, 0.5));
}

TEST(Compensator, ANetworkSchemeMakesANetworkCompensatorAndRecordsItsOutputs) {
  const RunConfig c = short_run("B");
  const std::unique_ptr<Scheme> b = schemes().make("B");
  const std::unique_ptr<Compensator> comp = make_compensator(*b, c, run_controller(c));
  ASSERT_NE(dynamic_cast<NetworkCompensator*>(comp.get()), nullptr);
  ASSERT_NE(comp->recorded(), nullptr);
  EXPECT_EQ(comp->recorded()->size(), network_outputs(*b, kJoints));
  const std::unique_ptr<Compensator> none =
      make_compensator(*schemes().make("uncompensated"), c, run_controller(c));
  EXPECT_EQ(none->recorded(), nullptr);
}

}  // namespace
}  // namespace rct
