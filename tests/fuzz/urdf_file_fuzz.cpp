// URDF robot descriptions (robots/*.urdf, `robot = "FILE.urdf"`, a robot file's urdf key): an
// accepted file is an arm whose reading is the same the second time; one that also passes the
// arm's checks (2 to 7 joints, D(q) invertible) has a finite forward dynamics at a fixed state,
// and a robot file naming it reads the same arm. Every refusal is one line.
#include "fuzz_input.hpp"
#include "rct/robot/chain_dynamics.hpp"
#include "rct/robot_file/robot_file.hpp"
#include "rct/robot_file/urdf_file.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::text_of(data, size);
  ArmDescription arm;
  if (!fuzz::accepted([&] { arm = parse_urdf(text, "fuzz.urdf"); })) return 0;
  const ArmDescription again = parse_urdf(text, "fuzz.urdf");
  if (again.joints() != arm.joints()) fuzz::finding("the same URDF read twice gave two arms");
  const auto same_arm = [](const ArmDescription& x, const ArmDescription& y, bool drives) {
    if (x.joints() != y.joints() || x.base_rotation != y.base_rotation || x.base_m != y.base_m ||
        x.end_point_m != y.end_point_m || x.gravity_mps2 != y.gravity_mps2)
      return false;
    for (int i = 0; i < x.joints(); ++i) {
      const LinkParams &a = x.links[std::size_t(i)], &b = y.links[std::size_t(i)];
      if (a.mass_kg != b.mass_kg || a.com_m != b.com_m || a.inertia_kgm2 != b.inertia_kgm2 ||
          a.placement_rotation != b.placement_rotation || a.placement_m != b.placement_m ||
          a.q_min_rad != b.q_min_rad || a.q_max_rad != b.q_max_rad)
        return false;
      if (drives &&
          (a.viscous_motor != b.viscous_motor || a.coulomb_pos_motor != b.coulomb_pos_motor ||
           a.coulomb_neg_motor != b.coulomb_neg_motor || a.gear_ratio != b.gear_ratio))
        return false;
    }
    return true;
  };
  if (!same_arm(arm, again, true)) fuzz::finding("the same URDF read twice gave two arms");
  ArmDescription checked;
  const std::string path = fuzz::write_input("fuzz.urdf", text).string();
  if (!fuzz::accepted([&] { checked = robot_description(path); })) return 0;
  with_chain(checked, [&](const auto& chain) {
    constexpr int N = chain_joints<std::decay_t<decltype(chain)>>::value;
    const ChainDynamics<N> dynamics(chain);
    const VecN<N> q = VecN<N>::LinSpaced(0.3, 1.2), qd = VecN<N>::LinSpaced(0.5, -0.2),
                  tau = VecN<N>::LinSpaced(1.0, -2.0);
    if (!dynamics.forward(q, qd, tau).allFinite())
      fuzz::finding("an accepted URDF gives a non-finite acceleration");
    return 0;
  });
  // The same URDF through a robot file beside it, which takes the same defaults.
  const std::string robot =
      fuzz::write_input("fuzz-urdf.toml", "name = \"fuzz\"\nurdf = \"fuzz.urdf\"\n");
  if (!same_arm(robot_description(robot), checked, true))
    fuzz::finding("a robot file naming the URDF read another arm");
  return 0;
}
