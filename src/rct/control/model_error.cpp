#include "rct/control/model_error.hpp"

#include <stdexcept>
#include <string>

#include "rct/random/random_stream.hpp"

namespace rct {

template <int N>
SerialChain<N> with_payload(const SerialChain<N>& chain, double payload_kg) {
  SerialChain<N> c = chain;
  if (payload_kg == 0.0) return c;
  LinkParams& l = c.links[N - 1];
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

template <int N>
SerialChain<N> nominal_model(const SerialChain<N>& plant, const ModelError& error) {
  if (error.mass_scale.size() != N || error.inertia_scale.size() != N)
    throw std::invalid_argument("model_error: " + std::to_string(error.mass_scale.size()) +
                                " mass and " + std::to_string(error.inertia_scale.size()) +
                                " inertia scales for an arm of " + std::to_string(N) + " joints");
  SerialChain<N> c = plant;
  RandomStream draws(error.perturb_seed);
  const auto factor = [&draws, p = error.perturb] { return 1.0 + draws.symmetric(p); };
  for (int i = 0; i < N; ++i) {  // p = 0 gives factors of exactly 1
    const double fm = factor(), fi = factor();
    c.links[i].mass_kg *= error.mass_scale[i] * fm;
    c.links[i].inertia_kgm2 *= error.inertia_scale[i] * fi;
  }
  c.include_friction = plant.include_friction && error.friction_modelled;
  c.include_motor_inertia = plant.include_motor_inertia && error.motor_inertia_modelled;
  return c;
}

#define RCT_MODEL_ERROR_FOR(N)                                         \
  template SerialChain<N> with_payload(const SerialChain<N>&, double); \
  template SerialChain<N> nominal_model(const SerialChain<N>&, const ModelError&);
RCT_MODEL_ERROR_FOR(2)
RCT_MODEL_ERROR_FOR(3)
RCT_MODEL_ERROR_FOR(4)
RCT_MODEL_ERROR_FOR(5)
RCT_MODEL_ERROR_FOR(6)
RCT_MODEL_ERROR_FOR(7)
#undef RCT_MODEL_ERROR_FOR

AnyChain with_payload(const AnyChain& chain, double payload_kg) {
  return std::visit([payload_kg](const auto& c) { return AnyChain(with_payload(c, payload_kg)); },
                    chain);
}

AnyChain nominal_model(const AnyChain& plant, const ModelError& error) {
  return std::visit([&error](const auto& c) { return AnyChain(nominal_model(c, error)); }, plant);
}

}  // namespace rct
