// URDF robot descriptions (robots/*.urdf, `robot = "FILE.urdf"`, a robot file's urdf key): an
// accepted file is an arm whose reading is the same the second time; one that also passes the
// arm's checks (2 to 7 joints, D(q) invertible) has a finite forward dynamics at a fixed state.
// Every refusal is one line.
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
  for (int i = 0; i < arm.joints(); ++i) {
    const LinkParams &a = arm.links[std::size_t(i)], &b = again.links[std::size_t(i)];
    if (a.mass_kg != b.mass_kg || a.inertia_kgm2 != b.inertia_kgm2 ||
        a.placement_rotation != b.placement_rotation || a.placement_m != b.placement_m)
      fuzz::finding("the same URDF read twice gave two arms");
  }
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
  return 0;
}
