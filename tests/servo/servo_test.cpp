// The realistic-servo options: encoder quantization, measurement noise, velocity
// estimates, computation delay, torque saturation and a payload picked up mid-run, each against
// a hand-computed expectation, and their bad values rejected naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/servo/actuator.hpp"
#include "rct/servo/sensor.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

TEST(Sensor, QuantizesOntoTheEncoderGridWithinHalfACount) {
  SensingParams p;
  p.encoder_counts = Vec3(1000, 800, 1000);
  const Chain3 chain = puma560();
  Sensor s(p, chain, 1e-3);
  for (int i = 0; i < kJoints; ++i)
    EXPECT_DOUBLE_EQ(
        s.resolution()[i],
        2 * std::numbers::pi / (p.encoder_counts[i] * std::abs(chain.links[i].gear_ratio)));
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 1000; ++trial) {
    const JointVec q = test::random_vec(rng, 3.0);
    JointVec q_m, qd_m;
    s.measure(q, JointVec::Zero(kJoints), q_m, qd_m);
    for (int i = 0; i < kJoints; ++i) {
      const double counts = q_m[i] / s.resolution()[i];
      EXPECT_NEAR(counts, std::round(counts), 1e-6) << "not on the grid";
      EXPECT_LE(std::abs(q_m[i] - q[i]), 0.5 * s.resolution()[i] * (1 + 1e-12));
    }
  }
}

TEST(Sensor, IdealSensingIsTheTrueStateBitForBit) {
  Sensor s(SensingParams{}, puma560(), 1e-3);
  EXPECT_TRUE(s.ideal());
  const JointVec q = Vec3(0.1, -0.2, 3.0), qd = Vec3(0.3, 0.0, -0.7);
  JointVec q_m, qd_m;
  s.measure(q, qd, q_m, qd_m);
  EXPECT_EQ(q_m, q);
  EXPECT_EQ(qd_m, qd);
}

std::vector<JointVec> noisy_measurements(long seed, double level) {
  SensingParams p;
  p.q_noise_rad = level;
  p.seed = seed;
  Sensor s(p, puma560(), 1e-3);
  std::vector<JointVec> out;
  for (int k = 0; k < 500; ++k) {
    JointVec q_m, qd_m;
    s.measure(JointVec::Constant(kJoints, 0.5), JointVec::Zero(kJoints), q_m, qd_m);
    out.push_back(q_m);
  }
  return out;
}

TEST(Sensor, NoiseIsReproduciblePerSeedAndHasItsLevel) {
  const auto a = noisy_measurements(7, 1e-4), b = noisy_measurements(7, 1e-4),
             c = noisy_measurements(8, 1e-4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum_sq = 0;
  for (const JointVec& v : a) sum_sq += (v.array() - 0.5).square().sum();
  const double sd = std::sqrt(sum_sq / (3.0 * double(a.size())));
  EXPECT_NEAR(sd, 1e-4, 0.1e-4);  // 1500 draws: the sample sd is within 10%
  for (const JointVec& v : noisy_measurements(7, 0.0))
    EXPECT_EQ(v, JointVec::Constant(kJoints, 0.5));
}

TEST(Sensor, DifferenceVelocityIsTheBackwardDifferenceOfTheMeasuredQ) {
  SensingParams p;
  p.encoder_counts = Vec3(1000, 800, 1000);
  p.velocity = VelocityEstimate::kDifference;
  const double T = 1e-3;
  Sensor s(p, puma560(), T);
  JointVec prev;
  for (int k = 0; k < 50; ++k) {
    const JointVec q = Vec3(0.2, -0.1, 2.9) + k * T * Vec3(0.5, -0.3, 0.8);
    const JointVec qd = Vec3(0.5, -0.3, 0.8);
    JointVec q_m, qd_m;
    s.measure(q, qd, q_m, qd_m);
    if (k == 0)
      EXPECT_EQ(qd_m, qd);  // no earlier measurement: starts at the true velocity
    else
      EXPECT_EQ(qd_m, JointVec((q_m - prev) / T));
    prev = q_m;
  }
}

TEST(Sensor, FilteredVelocityHasTheFirstOrderStepResponse) {
  SensingParams p;
  p.velocity = VelocityEstimate::kFiltered;
  p.velocity_cutoff_hz = 20.0;
  const double T = 1e-3, a = 1 - std::exp(-2 * std::numbers::pi * 20.0 * T);
  Sensor s(p, puma560(), T);
  // At rest, then q moving at 1 rad/s from sample 1 on: the differenced velocity steps 0 -> 1,
  // the filtered one follows 1 - (1 - a)^k.
  for (int k = 0; k < 200; ++k) {
    const JointVec q = JointVec::Constant(kJoints, k * T);
    JointVec q_m, qd_m;
    s.measure(q, JointVec::Zero(kJoints), q_m, qd_m);
    const double want = k == 0 ? 0.0 : 1.0 - std::pow(1.0 - a, k);
    EXPECT_NEAR(qd_m[0], want, 1e-9) << "k=" << k;
  }
}

TEST(Actuator, DelaysByWholeSamplesHoldingTheFirstCommand) {
  ActuationParams p;
  p.delay_samples = 1;
  Actuator one(p, kJoints);
  const std::vector<double> cmd{1, 2, 3, 4, 5};
  const std::vector<double> want{1, 1, 2, 3, 4};  // applied from t_{k+1}; the first is held
  for (std::size_t k = 0; k < cmd.size(); ++k)
    EXPECT_EQ(one.apply(JointVec::Constant(kJoints, cmd[k]))[0], want[k]) << "k=" << k;
  p.delay_samples = 2;
  Actuator two(p, kJoints);
  const std::vector<double> want2{1, 1, 1, 2, 3};
  for (std::size_t k = 0; k < cmd.size(); ++k)
    EXPECT_EQ(two.apply(JointVec::Constant(kJoints, cmd[k]))[0], want2[k]) << "k=" << k;
  Actuator none(ActuationParams{}, kJoints);
  for (double c : cmd) EXPECT_EQ(none.apply(JointVec::Constant(kJoints, c))[0], c);
}

TEST(Actuator, SaturationClampsJointByJoint) {
  ActuationParams p;
  p.saturate = true;
  p.torque_limit_nm = Vec3(10, 20, 30);
  Actuator a(p, kJoints);
  EXPECT_EQ(a.apply(Vec3(15, -25, 5)), Vec3(10, -20, 5));
  EXPECT_THROW(Actuator(p, 6), std::invalid_argument);  // three limits, six joints
}

/// Records the computed and applied torques and the true state of a run.
struct Recorder : SampleObserver {
  std::vector<JointVec> tau, applied, q;
  void on_sample(const SampleRecord& r) override {
    tau.push_back(r.tau);
    applied.push_back(r.tau_applied);
    q.push_back(r.q);
  }
};

RunConfig short_run() {
  RunConfig c;
  c.scheme = "B";
  c.cycles = 1;
  c.measure_cycle = 1;
  return c;
}

TEST(ServoLoop, OneSampleDelayAppliesLastSamplesTorque) {
  RunConfig c = short_run();
  c.actuation.delay_samples = 1;
  c.eta = 1e-5;  // a delay moves the learning's stability edge far below the ideal loop's
  Recorder r;
  ASSERT_FALSE(run_closed_loop(c, &r).diverged);
  EXPECT_EQ(r.applied[0], r.tau[0]);
  for (std::size_t k = 1; k + 1 < r.tau.size(); ++k) ASSERT_EQ(r.applied[k], r.tau[k - 1]);
}

TEST(ServoLoop, SaturationClampsTheAppliedTorqueAndRecordsIt) {
  RunConfig c = short_run();
  Recorder free;
  ASSERT_FALSE(run_closed_loop(c, &free).diverged);
  double peak2 = 0;
  for (std::size_t k = 0; k + 1 < free.tau.size(); ++k)
    peak2 = std::max(peak2, std::abs(free.tau[k][1]));
  c.actuation.saturate = true;
  c.actuation.torque_limit_nm = Vec3(1e3, 0.9 * peak2, 1e3);
  Recorder sat;
  const RunResult res = run_closed_loop(c, &sat);
  long clamped = 0;
  for (std::size_t k = 0; k + 1 < sat.tau.size(); ++k) {
    EXPECT_LE(std::abs(sat.applied[k][1]), 0.9 * peak2);
    if (std::abs(sat.tau[k][1]) > 0.9 * peak2) {
      ++clamped;
      EXPECT_EQ(std::abs(sat.applied[k][1]), 0.9 * peak2);
    } else {
      EXPECT_EQ(sat.applied[k], sat.tau[k]);
    }
  }
  EXPECT_GT(clamped, 0);
  EXPECT_FALSE(res.diverged);
}

TEST(ServoLoop, PayloadAppearsAtItsTime) {
  RunConfig none = short_run(), later = short_run(), always = short_run();
  later.model_error.payload_kg = always.model_error.payload_kg = 2.0;
  later.model_error.payload_at_s = 1.5;  // sample 1500
  Recorder rn, rl, ra;
  ASSERT_FALSE(run_closed_loop(none, &rn).diverged);
  ASSERT_FALSE(run_closed_loop(later, &rl).diverged);
  ASSERT_FALSE(run_closed_loop(always, &ra).diverged);
  // Up to the sample it appears at, the run is the payload-free one, bit for bit; one sample
  // later it differs; from the start, it is the run with the payload throughout.
  for (std::size_t k = 0; k <= 1500; ++k) ASSERT_EQ(rl.q[k], rn.q[k]) << "k=" << k;
  EXPECT_NE(rl.q[1501], rn.q[1501]);
  RunConfig at_zero = always;
  at_zero.model_error.payload_at_s = 0.0;
  EXPECT_EQ(run_closed_loop(at_zero).metrics.position.sum_squared(),
            run_closed_loop(always).metrics.position.sum_squared());
}

/// E_p recomputed from the recorded true state over the measured window (samples 1..N).
struct TrueErrorRecorder : SampleObserver {
  double sum_sq = 0;
  long k = 0;
  void on_sample(const SampleRecord& r) override {
    if (k++ > 0) sum_sq += (r.ref->q - r.q).squaredNorm();
  }
};

TEST(ServoLoop, MeasuresKeepTheTrueStateWhileTheLoopSeesMeasurements) {
  RunConfig c = short_run();
  c.scheme = "uncompensated";
  c.sensing.q_noise_rad = 1e-3;
  c.sensing.encoder_counts = Vec3(250, 200, 250);
  TrueErrorRecorder r;
  const RunResult noisy = run_closed_loop(c, &r);
  ASSERT_FALSE(noisy.diverged);
  // E_p is the true error's: equal to the one recomputed from the plant's state (the measured
  // error would add ~1e-6 rad^2 of noise per sample, 0.1% here).
  EXPECT_NEAR(noisy.metrics.position.sum_squared() / r.sum_sq, 1.0, 1e-12);
  // ... while the loop saw the measurements: the run differs from the ideal one.
  RunConfig ideal = short_run();
  ideal.scheme = "uncompensated";
  EXPECT_NE(noisy.metrics.position.sum_squared(),
            run_closed_loop(ideal).metrics.position.sum_squared());
}

TEST(ServoKeys, DefaultsAreTheIdealLoopAndRoundTrip) {
  const RunConfig c;
  EXPECT_EQ(get_parameter(c, "sensing.encoder_counts"), "0,0,0");
  EXPECT_EQ(get_parameter(c, "sensing.velocity"), "exact");
  EXPECT_EQ(get_parameter(c, "servo.delay_samples"), "0");
  EXPECT_EQ(get_parameter(c, "servo.saturate"), "false");
  EXPECT_EQ(get_parameter(c, "model_error.payload_at_s"), "0");
  RunConfig d;
  set_parameter(d, "sensing.encoder_counts", "1000,800,1000");
  set_parameter(d, "sensing.velocity", "filtered");
  EXPECT_EQ(get_parameter(d, "sensing.encoder_counts"), "1000,800,1000");
  EXPECT_EQ(d.sensing.velocity, VelocityEstimate::kFiltered);
}

std::string rejection(const std::vector<std::pair<std::string, std::string>>& settings) {
  RunConfig c;
  try {
    for (const auto& [k, v] : settings) set_parameter(c, k, v);
    validate(c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ServoKeys, BadValuesAreOneLineErrorsNamingTheKey) {
  const std::vector<std::pair<std::vector<std::pair<std::string, std::string>>, std::string>> cases{
      {{{"sensing.encoder_counts", "-5"}}, "sensing.encoder_counts"},
      {{{"sensing.q_noise_rad", "-1e-3"}}, "sensing.q_noise_rad"},
      {{{"sensing.velocity_cutoff_hz", "0"}}, "sensing.velocity_cutoff_hz"},
      {{{"sensing.velocity", "kalman"}}, "sensing.velocity"},
      {{{"sensing.seed", "-1"}}, "sensing.seed"},
      {{{"servo.delay_samples", "-1"}}, "servo.delay_samples"},
      {{{"servo.delay_samples", "8000"}}, "servo.delay_samples"},  // the run is 8000 samples
      {{{"servo.saturate", "true"}}, "servo.torque_limit_nm"},     // limits still 0
      {{{"servo.saturate", "true"}, {"servo.torque_limit_nm", "50,-1,50"}},
       "servo.torque_limit_nm"},
      {{{"model_error.payload_at_s", "8"}}, "model_error.payload_at_s"},
      {{{"model_error.payload_at_s", "-1"}}, "model_error.payload_at_s"},
  };
  for (const auto& [settings, key] : cases) {
    const std::string msg = rejection(settings);
    EXPECT_NE(msg.find(key), std::string::npos) << settings[0].first << " -> " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_EQ(rejection({{"servo.delay_samples", "2"},
                       {"servo.saturate", "true"},
                       {"servo.torque_limit_nm", "50,100,50"},
                       {"sensing.velocity", "filtered"}}),
            "accepted");
}

}  // namespace
}  // namespace rct
