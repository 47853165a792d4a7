#include "rct/control/model_error.hpp"

#include "rct/random/random_stream.hpp"

namespace rct {

Chain3 with_payload(const Chain3& chain, double payload_kg) {
  Chain3 c = chain;
  if (payload_kg == 0.0) return c;
  LinkParams& l = c.links[kJoints - 1];
  const Vec3 p = chain.end_point_m;  // in the last frame
  const double m = l.mass_kg + payload_kg;
  const Vec3 com = (l.mass_kg * l.com_m + payload_kg * p) / m;
  // Parallel-axis theorem: move both inertias to the combined centre of mass.
  l.inertia_kgm2 = l.inertia_kgm2 + point_mass_inertia(l.mass_kg, l.com_m - com) +
                   point_mass_inertia(payload_kg, p - com);
  l.mass_kg = m;
  l.com_m = com;
  return c;
}

Chain3 nominal_model(const Chain3& plant, const ModelError& error) {
  Chain3 c = plant;
  RandomStream draws(error.perturb_seed);
  const auto factor = [&draws, p = error.perturb] { return 1.0 + draws.symmetric(p); };
  for (int i = 0; i < kJoints; ++i) {  // p = 0 gives factors of exactly 1
    const double fm = factor(), fi = factor();
    c.links[i].mass_kg *= error.mass_scale[i] * fm;
    c.links[i].inertia_kgm2 *= error.inertia_scale[i] * fi;
  }
  c.include_friction = plant.include_friction && error.friction_modelled;
  c.include_motor_inertia = plant.include_motor_inertia && error.motor_inertia_modelled;
  return c;
}

}  // namespace rct
