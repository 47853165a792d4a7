// Robot files (robots/*.toml, `robot = "FILE"`): an accepted file is a chain the simulation can
// integrate (finite parameters, positive-definite D at a random state, a finite forward dynamics)
// that reads the same the second time, and a run configuration takes it by path.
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
  if (!fuzz::accepted([&] { set_parameter(cfg, "robot", path); })) return 0;
  if (cfg.arm.links[1].mass_kg != chain.links[1].mass_kg)
    fuzz::finding("the robot parameter read another arm than the file's");
  return 0;
}
