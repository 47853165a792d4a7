// Iterative learning control (schemes/ilc.hpp): the next cycle adds the gain times the leading
// error (PD and model-based updates), the error falls cycle to cycle, and the wrapped Q-filter at
// the cycle boundary.
#include "rct/schemes/ilc.hpp"

#include <gtest/gtest.h>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/control/compensator.hpp"
#include "rct/schemes/ilc_q_filter.hpp"
#include "rct/schemes/scheme.hpp"
#include "schemes/scheme_config.hpp"

namespace rct {
namespace {

// ILC with the Q-filter open (cutoff far above the sample rate) and a one-sample lead: cycle 2's
// phi_a at sample i is gamma (K_P e + K_D edot) of sample i + 1 (for the last sample, the first
// of cycle 2, seen before the cycle closes).
TEST(Ilc, TheNextCycleAddsTheGainTimesTheLeadingError) {
  RunConfig cfg = test::scheme_config("ilc");
  cfg.task.period_s = 0.01;  // ten samples per cycle
  cfg.block<IlcParams>().gain = 0.5;
  cfg.block<IlcParams>().q_cutoff_hz = 1e9;
  const auto comp = make_compensator(*schemes().make("ilc"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(kJoints), JointVec::Zero(kJoints),
                           JointVec::Zero(kJoints)};  // Eigen leaves {} unset
  const JointVec z = JointVec::Zero(kJoints);
  const auto e_of = [](long k) { return Vec3(0.001 * k, -0.002, 0.0005 * k * k); };
  const auto ed_of = [](long k) { return Vec3(0.01, 0.003 * k, -0.02); };
  const double T = 1e-3;
  std::vector<JointVec> second(10);
  for (long k = 0; k < 20; ++k) {
    const TrackingError err{e_of(k), ed_of(k), z};
    const SampleView v{k, k * T, T, ref, z, z, err, cfg.gains};
    if (k > 0) comp->learn(v);
    Compensation c(kJoints);
    comp->compensate(v, c);
    if (k < 10) {
      EXPECT_EQ(c.phi_a, z) << "first cycle, sample " << k;
    } else {
      second[k - 10] = c.phi_a;
    }
  }
  for (long i = 0; i < 10; ++i) {
    const JointVec want =
        0.5 * (cfg.gains.kp.cwiseProduct(e_of(i + 1)) + cfg.gains.kd.cwiseProduct(ed_of(i + 1)));
    EXPECT_LT((second[i] - want).cwiseAbs().maxCoeff(), 1e-12) << "sample " << i;
  }
}

TEST(Ilc, ItsErrorFallsCycleToCycleOnTheCircle) {
  RunConfig cfg = test::scheme_config("ilc");
  cfg.block<IlcParams>().gain = 0.3;
  cfg.cycles = 6;
  cfg.measure_cycle = 6;
  const RunResult r = run_closed_loop(cfg);
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_EQ(r.cycle_position.size(), 6u);
  for (std::size_t c = 1; c < 6; ++c)
    EXPECT_LT(r.cycle_position[c].sum_squared(), 0.8 * r.cycle_position[c - 1].sum_squared())
        << "cycle " << c + 1;
}

// The model-based ILC: cycle 2's phi_a at sample i is gamma (edd + K_D edot + K_P e) of sample
// i + 1 (Q-filter open, one-sample lead).
TEST(IlcForms, TheModelBasedUpdateAddsTheGainTimesTheLeadingV) {
  RunConfig cfg = test::scheme_config("ilc");
  cfg.task.period_s = 0.01;  // ten samples per cycle
  cfg.block<IlcParams>().gain = 0.7;
  cfg.block<IlcParams>().type = IlcType::kModel;
  cfg.block<IlcParams>().q_cutoff_hz = 1e9;
  const auto comp = make_compensator(*schemes().make("ilc"), cfg, run_controller(cfg));
  const JointReference ref{JointVec::Zero(kJoints), JointVec::Zero(kJoints),
                           JointVec::Zero(kJoints)};  // Eigen leaves {} unset
  const JointVec z = JointVec::Zero(kJoints);
  const auto e_of = [](long k) { return Vec3(0.001 * k, -0.002, 0.0005 * k * k); };
  const auto ed_of = [](long k) { return Vec3(0.01, 0.003 * k, -0.02); };
  const auto edd_of = [](long k) { return Vec3(0.5 - 0.1 * k, 0.2, 0.03 * k); };
  const double T = 1e-3;
  std::vector<JointVec> second(10);
  for (long k = 0; k < 20; ++k) {
    const TrackingError err{e_of(k), ed_of(k), edd_of(k)};
    const SampleView v{k, k * T, T, ref, z, z, err, cfg.gains};
    if (k > 0) comp->learn(v);
    Compensation c(kJoints);
    comp->compensate(v, c);
    if (k >= 10) second[k - 10] = c.phi_a;
  }
  for (long i = 0; i < 10; ++i) {
    const JointVec want = 0.7 * (edd_of(i + 1) + cfg.gains.kd.cwiseProduct(ed_of(i + 1)) +
                                 cfg.gains.kp.cwiseProduct(e_of(i + 1)));
    EXPECT_LT((second[i] - want).cwiseAbs().maxCoeff(), 1e-12) << "sample " << i;
  }
}

// The wrapped Q-filter is the forward-backward low-pass of the infinite periodic signal: here the
// same recursion run over 300 periods forward and then 300 backward, reading the middle ones. At
// the boundary a step between the cycle's last and first samples is smoothed on both sides, where
// the unwrapped filter leaves the first sample where it was.
TEST(IlcForms, TheWrappedQFilterIsThePeriodicSignalsFilterAtTheBoundary) {
  const int n = 9, periods = 300;
  const double a = 0.35;
  Eigen::MatrixXd x(2, n);
  for (int i = 0; i < n; ++i) {
    x(0, i) = i < 3 ? 1.0 : 0.0;  // a pulse at the start: its tail wraps to the end
    x(1, i) = std::sin(0.9 * i) + 0.1 * i;
  }
  Eigen::MatrixXd wrapped = x, open = x;
  zero_phase_lowpass(wrapped, a, true);
  zero_phase_lowpass(open, a, false);
  for (int j = 0; j < 2; ++j) {
    std::vector<double> f(std::size_t(n * periods));
    double y = 0;
    for (int k = 0; k < n * periods; ++k) f[std::size_t(k)] = y += a * (x(j, k % n) - y);
    y = 0;
    for (int k = n * periods - 1; k >= 0; --k) f[std::size_t(k)] = y += a * (f[std::size_t(k)] - y);
    const int mid = n * (periods / 2);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(wrapped(j, i), f[std::size_t(mid + i)], 1e-12) << "row " << j << " sample " << i;
  }
  // The pulse's filtered tail reaches the cycle's last sample only when wrapped.
  EXPECT_GT(wrapped(0, n - 1), 0.05);
  EXPECT_LT(open(0, n - 1), 0.5 * wrapped(0, n - 1));
  // A constant passes either way.
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(1, n, 2.5);
  zero_phase_lowpass(c, a, true);
  EXPECT_LT((c.array() - 2.5).abs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace rct
