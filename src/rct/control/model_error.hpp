// How the controller's nominal model differs from the plant.
#pragma once

#include <array>
#include <cstdint>

#include "rct/robot/any_chain.hpp"

namespace rct {

/// The nominal-model error, as a transformation of the plant's parameters.
///
/// Default (the one every result uses unless it says otherwise): the nominal model
/// underestimates every link's mass and inertia tensor by 20% (scale 0.8), models the rotor
/// inertia, and leaves friction out. This is the error the paper's numbers suggest (see
/// docs/model.md): with it the uncompensated high-gain run lands near the paper's E_p,
/// and friction, unmodelled, carries most of the error, as in a computed-torque controller
/// built from a rigid-body model.
struct ModelError {
  /// One per link (per joint of the arm: config/parameters.cpp fits them to the robot).
  JointVec mass_scale = JointVec::Constant(kJoints, 0.8);     ///< nominal m_i = scale * m_i
  JointVec inertia_scale = JointVec::Constant(kJoints, 0.8);  ///< nominal I_i = scale * I_i
  bool friction_modelled = false;      ///< the nominal model includes the plant's friction
  bool motor_inertia_modelled = true;  ///< the nominal model includes Jm G^2
  double payload_kg = 0.0;  ///< a point mass at the end point that the nominal model ignores
  /// When the payload appears (picked up at the first sample at or after it); 0 = from the start.
  double payload_at_s = 0.0;
  /// Random perturbation on top of the scales, as Corke's SerialLink.perturb(p): every link's
  /// mass and inertia are multiplied by independent factors drawn uniformly from [1-p, 1+p]
  /// (RandomStream::symmetric seeded with perturb_seed; mass then inertia, link by link).
  double perturb = 0.0;
  std::uint64_t perturb_seed = 1;
};

/// The plant with an unmodelled payload added (a point mass at the end point, on the last link).
template <int N>
SerialChain<N> with_payload(const SerialChain<N>& chain, double payload_kg);
AnyChain with_payload(const AnyChain& chain, double payload_kg);

/// The controller's nominal model: the plant (without its payload) transformed by `error`, whose
/// scales have one entry per link (std::invalid_argument otherwise).
template <int N>
SerialChain<N> nominal_model(const SerialChain<N>& plant_without_payload, const ModelError& error);
AnyChain nominal_model(const AnyChain& plant_without_payload, const ModelError& error);

}  // namespace rct
