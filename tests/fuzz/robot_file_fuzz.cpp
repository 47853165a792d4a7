// Robot files (robots/*.toml, `robot = "FILE"`): an accepted file is a chain whose forward
// dynamics is finite at a fixed state, that reads the same the second time, and that the `robot`
// parameter takes by its path, to the same arm.
#include <cmath>

#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot_file/robot_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  Chain3 chain;
  if (!fuzz::accepted([&] { chain = parse_robot(text, "fuzz-robot.toml"); })) return 0;
  const ChainDynamics<kJoints> dynamics(chain);
  const JointVec q(0.3, -0.4, 1.2), qd(0.5, -0.2, 0.1), tau(1.0, -2.0, 0.5);
  const JointVec qdd = dynamics.forward(q, qd, tau);
  if (!qdd.allFinite()) fuzz::finding("an accepted robot file gives a non-finite acceleration");
  const Chain3 again = parse_robot(text, "fuzz-robot.toml");
  for (int i = 0; i < kJoints; ++i)
    if (again.links[i].mass_kg != chain.links[i].mass_kg ||
        again.links[i].inertia_kgm2 != chain.links[i].inertia_kgm2)
      fuzz::finding("the same robot file read twice gave two arms");
  RunConfig cfg;
  const std::string path = fuzz::write_input("fuzz-robot.toml", text).string();
  try {
    set_parameter(cfg, "robot", path);
  } catch (const ConfigError& e) {
    fuzz::finding(std::string("the robot parameter refused a file the reader took: ") + e.what());
  }
  for (int i = 0; i < kJoints; ++i) {
    const LinkParams &a = cfg.arm.links[i], &b = chain.links[i];
    if (a.a_m != b.a_m || a.alpha_rad != b.alpha_rad || a.d_m != b.d_m || a.mass_kg != b.mass_kg ||
        a.com_m != b.com_m || a.inertia_kgm2 != b.inertia_kgm2 || a.gear_ratio != b.gear_ratio ||
        a.q_min_rad != b.q_min_rad || a.q_max_rad != b.q_max_rad)
      fuzz::finding("the robot parameter read another arm than the file's");
  }
  return 0;
}
