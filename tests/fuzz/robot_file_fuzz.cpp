// Robot files (robots/*.toml, `robot = "FILE"`): an accepted file is an arm of 2 to 7 joints whose
// forward dynamics is finite at a fixed state and that reads the same the second time, and the
// chain the `robot` parameter takes by its path.
#include <cmath>

#include "fuzz_input.hpp"
#include "rct/config/parameters.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot_file/robot_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  ArmDescription arm;
  if (!fuzz::accepted([&] { arm = parse_robot_description(text, "fuzz-robot.toml"); })) return 0;
  with_chain(arm, [&](const auto& chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    const ChainDynamics<N> dynamics(chain);
    const VecN<N> q = VecN<N>::LinSpaced(0.3, 1.2), qd = VecN<N>::LinSpaced(0.5, -0.2),
                  tau = VecN<N>::LinSpaced(1.0, -2.0);
    if (!dynamics.forward(q, qd, tau).allFinite())
      fuzz::finding("an accepted robot file gives a non-finite acceleration");
    return 0;
  });
  const ArmDescription again = parse_robot_description(text, "fuzz-robot.toml");
  for (int i = 0; i < arm.joints(); ++i)
    if (again.links[std::size_t(i)].mass_kg != arm.links[std::size_t(i)].mass_kg ||
        again.links[std::size_t(i)].inertia_kgm2 != arm.links[std::size_t(i)].inertia_kgm2)
      fuzz::finding("the same robot file read twice gave two arms");
  RunConfig cfg;
  const std::string path = fuzz::write_input("fuzz-robot.toml", text).string();
  try {
    set_parameter(cfg, "robot", path);
  } catch (const ConfigError& e) {
    fuzz::finding(std::string("the robot parameter refused a file the reader took: ") + e.what());
  }
  if (cfg.joints() != arm.joints()) fuzz::finding("the robot parameter read another joint count");
  for (int i = 0; i < arm.joints(); ++i) {
    const LinkParams& a = std::visit(
        [i](const auto& c) -> const LinkParams& { return c.links[std::size_t(i)]; }, cfg.arm);
    const LinkParams& b = arm.links[std::size_t(i)];
    if (a.a_m != b.a_m || a.alpha_rad != b.alpha_rad || a.d_m != b.d_m || a.mass_kg != b.mass_kg ||
        a.com_m != b.com_m || a.inertia_kgm2 != b.inertia_kgm2 || a.gear_ratio != b.gear_ratio ||
        a.q_min_rad != b.q_min_rad || a.q_max_rad != b.q_max_rad)
      fuzz::finding("the robot parameter read another arm than the file's");
  }
  return 0;
}
