// The shared reference table: every sample the very bits the task computes, one table per (path,
// arm kinematics, T) shared between runs, a longer table for a longer run, and runs too long for
// memory left to compute their own.
#include "rct/task/sampled_reference.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "rct/robot/kinematics.hpp"
#include "rct/robot_file/robot_file.hpp"

namespace rct {
namespace {

bool same_bits(const JointVec& a, const JointVec& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * kJoints) == 0;
}

TEST(SampledReference, EverySampleIsTheTasksOwnComputationToTheBit) {
  PathParams p;
  p.shape = PathShape::kFigureEight;
  const PathTask task(puma560(), p);
  const double T = 7e-4;  // not a power of two: k T is rounded, as in the loop
  const SampledReference table(task, T, 12000);  // past two periods, where sin(w t) drifts
  ASSERT_EQ(table.size(), 12001);
  for (long k = 0; k <= 12000; k += 7) {
    const CartesianReference cart = task.cartesian(double(k) * T);
    const JointReference ref = task.joint(double(k) * T, cart);
    ASSERT_TRUE(same_bits(table.joint(k).q, ref.q)) << k;
    ASSERT_TRUE(same_bits(table.joint(k).qd, ref.qd)) << k;
    ASSERT_TRUE(same_bits(table.joint(k).qdd, ref.qdd)) << k;
    ASSERT_EQ(std::memcmp(table.x(k).data(), cart.x.data(), sizeof(double) * 3), 0) << k;
  }
}

// Each test uses a path of its own (a start phase no other test or run uses), so that the
// process-wide memo holds nothing for it whatever ran before in the same process.
PathParams own_path(double start_phase_deg) {
  PathParams p;
  p.start_phase_deg = start_phase_deg;
  return p;
}

TEST(SampledReference, OneTablePerPathArmAndSampleTime) {
  const PathParams path = own_path(11.0);
  const PathTask task(puma560(), path);
  const auto a = shared_reference(task, 1e-3, 8000);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->size(), 8001);
  EXPECT_EQ(shared_reference(task, 1e-3, 4000), a);  // a shorter run reads the same table

  // Friction and masses do not move the reference: the same table.
  Chain3 heavier = puma560();
  heavier.links[1].mass_kg *= 1.5;
  heavier.links[2].viscous_motor *= 2.0;
  EXPECT_EQ(shared_reference(PathTask(heavier, path), 1e-3, 8000), a);

  // Another T, another path or another geometry is another table.
  EXPECT_NE(shared_reference(task, 2e-3, 4000), a);
  PathParams tilted = path;
  tilted.tilt_deg = 30.0;
  EXPECT_NE(shared_reference(PathTask(puma560(), tilted), 1e-3, 8000), a);
  Chain3 longer = puma560();
  longer.end_point_m.z() += 0.01;
  EXPECT_NE(shared_reference(PathTask(longer, path), 1e-3, 8000), a);
  // A joint range chooses the turn the path starts on (PathTask), so it is part of the key.
  Chain3 limited = puma560();
  limited.links[2].q_min_rad = -4.0;
  limited.links[2].q_max_rad = 1.0;
  EXPECT_NE(shared_reference(PathTask(limited, path), 1e-3, 8000), a);
  // A general placement (a URDF's) or a moved base is geometry too, though a placed link's DH
  // fields are all zero (two URDF arms shared one table before).
  const Chain3 placed =
      std::get<Chain3>(robot_arm(std::string(RCT_SOURCE_DIR) + "/robots/puma560-3-urdf.toml"));
  Chain3 shorter = placed;
  shorter.links[1].placement_m.x() -= 0.03;
  PathParams numerical = path;
  numerical.ik = IkMethod::kNumerical;
  numerical.ik_start_rad = Vec3(0.45, 0.86, -2.94);
  const auto p = shared_reference(PathTask(placed, numerical), 1e-3, 8000);
  EXPECT_NE(shared_reference(PathTask(shorter, numerical), 1e-3, 8000), p);
  Chain3 moved = placed;
  moved.base_m.z() += 0.02;
  EXPECT_NE(shared_reference(PathTask(moved, numerical), 1e-3, 8000), p);
  EXPECT_EQ(shared_reference(PathTask(placed, numerical), 1e-3, 8000), p);

  // A longer run gets a longer table, and the one in use stays whole for its runs.
  const auto b = shared_reference(task, 1e-3, 16000);
  EXPECT_EQ(b->size(), 16001);
  EXPECT_EQ(a->size(), 8001);
  EXPECT_TRUE(same_bits(a->joint(8000).q, b->joint(8000).q));
  EXPECT_EQ(shared_reference(task, 1e-3, 8000), b);
}

TEST(SampledReference, SignedZerosAreTwoKeys) {
  PathParams plus = own_path(0.0), minus = own_path(-0.0);
  plus.tilt_deg = minus.tilt_deg = 17.0;  // a path of this test's own
  EXPECT_NE(shared_reference(PathTask(puma560(), plus), 1e-3, 100),
            shared_reference(PathTask(puma560(), minus), 1e-3, 100));
}

TEST(SampledReference, ARunTooLongForMemoryComputesItsOwn) {
  const PathTask task(puma560(), own_path(13.0));
  EXPECT_EQ(shared_reference(task, 1e-3, 1000, 1000), nullptr);  // 1001 samples, limit 1000
  EXPECT_NE(shared_reference(task, 1e-3, 999, 1000), nullptr);
  // At the default limit: one sample past kMaxSharedSamples is refused before any table is built.
  EXPECT_EQ(shared_reference(task, 1e-3, kMaxSharedSamples), nullptr);
}

}  // namespace
}  // namespace rct
