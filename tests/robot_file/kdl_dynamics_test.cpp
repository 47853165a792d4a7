// Every shipped arm's dynamics against Orocos KDL (liborocos-kdl-dev, a test-only dependency): the
// same DH rows and inertial parameters built into a KDL::Chain, or the same URDF read by
// kdl_parser (libkdl-parser-dev), whose ChainDynParam (a composite rigid body and a Newton–Euler
// of its own) gives D(q), C(q, qd) qd and G(q). A binary of its own, built where CMake finds KDL
// and kdl_parser (scripts/install-deps.sh installs them).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>

#include "rct/io/atomic_file.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/robot_file/robot_format.hpp"

namespace rct {
namespace {

// Standard DH: a segment turns about its root frame's z, then its tip is Rz(theta_offset) Tz(d)
// Tx(a) Rx(alpha) away (KDL::Frame::DH), and its inertia is about the centre of mass, in the tip
// frame (link i's frame i), as LinkParams holds it. The reflected rotor inertia Jm G^2 is the
// joint's own inertia.
KDL::Joint kdl_joint(const LinkParams& l, bool rotor) {
  const double g = std::abs(l.gear_ratio);
  return KDL::Joint(KDL::Joint::RotZ, 1.0, 0.0, rotor ? l.motor_inertia_kgm2 * g * g : 0.0);
}

KDL::RigidBodyInertia kdl_inertia(const LinkParams& l) {
  const Mat3& i = l.inertia_kgm2;
  return KDL::RigidBodyInertia(
      l.mass_kg, KDL::Vector(l.com_m.x(), l.com_m.y(), l.com_m.z()),
      KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
}

KDL::Chain kdl_chain(const ArmDescription& arm, bool rotor) {
  KDL::Chain chain;
  for (const LinkParams& l : arm.links)
    chain.addSegment(KDL::Segment(kdl_joint(l, rotor),
                                  KDL::Frame::DH(l.a_m, l.alpha_rad, l.d_m, l.theta_offset_rad),
                                  kdl_inertia(l)));
  return chain;
}

// The file's rows as written, before any conversion.
RobotDescription raw_rows(const std::string& file) {
  const auto text = read_text_file(file);
  if (!text) throw std::runtime_error("cannot read " + file);
  RobotDescription robot;
  robot_format().read(parse_toml(*text, file), robot, document_site(file));
  return robot;
}

// A modified-DH file's rows as written, before rct's conversion to the standard table: joint i
// turns after a fixed Rx(alpha_{i-1}) Tx(a_{i-1}) (the row's a and alpha), its segment's tip is
// Tz(d_i) on, which is Craig's frame i, where the file gives the centre of mass and inertia. So
// the conversion in robot_file.cpp is checked too, not shared with the truth.
KDL::Chain kdl_chain_modified(const RobotDescription& robot, bool rotor) {
  KDL::Chain chain;
  for (const RobotJoint& j : robot.joints) {
    const LinkParams& l = j.link;
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Joint::Fixed),
        KDL::Frame(KDL::Rotation::RotX(l.alpha_rad)) * KDL::Frame(KDL::Vector(l.a_m, 0.0, 0.0))));
    chain.addSegment(
        KDL::Segment(kdl_joint(l, rotor),
                     KDL::Frame(KDL::Rotation::RotZ(l.theta_offset_rad), KDL::Vector(0, 0, l.d_m)),
                     kdl_inertia(l)));
  }
  return chain;
}

// The URDF read by kdl_parser, from its root to its one leaf (rct's reader refuses branches).
KDL::Chain kdl_chain_of_urdf(const std::string& file) {
  const auto xml = read_text_file(file);
  if (!xml) throw std::runtime_error("cannot read " + file);
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(*xml, tree))
    throw std::runtime_error("kdl_parser refused " + file);
  std::string leaf;
  for (const auto& [name, element] : tree.getSegments())
    if (GetTreeElementChildren(element).empty()) leaf = name;
  KDL::Chain chain;
  if (!tree.getChain(tree.getRootSegment()->first, leaf, chain))
    throw std::runtime_error("no chain to " + leaf + " in " + file);
  return chain;
}

std::vector<std::string> shipped_arms() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(RCT_SOURCE_DIR) + "/robots"))
    if (e.path().extension() == ".toml" || e.path().extension() == ".urdf")
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

template <int N>
void expect_kdl_dynamics(const SerialChain<N>& chain, const KDL::Chain& kdl, std::mt19937& rng) {
  const Vec3& g = chain.gravity_mps2;
  KDL::ChainDynParam param(kdl, KDL::Vector(g.x(), g.y(), g.z()));
  std::uniform_real_distribution<double> angle(-3.1, 3.1), rate(-2.0, 2.0);
  for (int k = 0; k < 40; ++k) {
    VecN<N> q, qd;
    KDL::JntArray kq(N), kqd(N), kc(N), kg(N);
    for (int i = 0; i < N; ++i) {
      kq(i) = q[i] = angle(rng);
      kqd(i) = qd[i] = rate(rng);
    }
    KDL::JntSpaceInertiaMatrix kd(N);
    ASSERT_EQ(param.JntToMass(kq, kd), 0);
    ASSERT_EQ(param.JntToCoriolis(kq, kqd, kc), 0);
    ASSERT_EQ(param.JntToGravity(kq, kg), 0);
    ChainFrames<N> f;
    forward_kinematics(chain, q, f);
    const MatN<N> d = mass_matrix(chain, f);
    const VecN<N> c = coriolis_torque(chain, f, qd), gr = gravity_torque(chain, f);
    const double scale = 1.0 + d.cwiseAbs().maxCoeff();
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) EXPECT_NEAR(d(i, j), kd(i, j), 1e-10 * scale) << i << j;
      EXPECT_NEAR(c[i], kc(i), 1e-10 * scale) << i;
      EXPECT_NEAR(gr[i], kg(i), 1e-10 * (1.0 + gr.cwiseAbs().maxCoeff())) << i;
    }
  }
}

TEST(KdlDynamics, EveryShippedArmHasKdlsDynamics) {
  std::mt19937 rng(5);
  const std::vector<std::string> files = shipped_arms();
  ASSERT_GE(files.size(), 3u);
  for (const std::string& file : files) {
    const bool urdf = std::filesystem::path(file).extension() == ".urdf";
    const RobotDescription raw = urdf ? RobotDescription{} : raw_rows(file);
    if (urdf || !raw.urdf.empty()) {  // kdl_parser gives its joints no rotor inertia
      SCOPED_TRACE(file + ", as kdl_parser reads its URDF");
      const std::string source =
          urdf ? file : (std::filesystem::path(file).parent_path() / raw.urdf).string();
      with_chain(robot_description(file), [&](auto chain) {
        chain.include_motor_inertia = false;
        expect_kdl_dynamics(chain, kdl_chain_of_urdf(source), rng);
        return 0;
      });
      continue;
    }
    for (const bool rotor : {false, true}) {
      SCOPED_TRACE(file + (rotor ? ", rotor inertia in" : ", rotor inertia out"));
      const ArmDescription arm = robot_description(file);
      with_chain(arm, [&](auto chain) {
        chain.include_motor_inertia = rotor;
        expect_kdl_dynamics(
            chain,
            raw.convention == "modified" ? kdl_chain_modified(raw, rotor) : kdl_chain(arm, rotor),
            rng);
        return 0;
      });
    }
  }
}

// General joint placements (a moved base, tilted axes, a massive link fixed inside the chain):
// what the shipped URDFs, all of whose axes are z, do not exercise.
TEST(KdlDynamics, AUrdfOfGeneralPlacementsHasKdlsDynamics) {
  std::mt19937 rng(8);
  const std::string file = std::string(RCT_SOURCE_DIR) + "/tests/data/tilted.urdf";
  const ArmDescription arm = robot_description(file);
  ASSERT_EQ(arm.joints(), 5);
  with_chain(arm, [&](const auto& chain) {
    expect_kdl_dynamics(chain, kdl_chain_of_urdf(file), rng);
    return 0;
  });
}

// The built-in arm, which no file describes (robots/puma560-3.toml is checked equal to it in
// robot_file_test.cpp).
TEST(KdlDynamics, TheBuiltInArmHasKdlsDynamics) {
  std::mt19937 rng(6);
  const ArmDescription arm = describe_arm(puma560());
  expect_kdl_dynamics(puma560(), kdl_chain(arm, true), rng);
}

}  // namespace
}  // namespace rct
