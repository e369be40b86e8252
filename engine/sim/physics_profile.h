// Named physics conventions (docs/protocol.md §2.6): which mass properties and which contact constants a run uses.
#pragma once

#include <string>
#include <vector>

#include "engine/mesh/convention_mass_properties.h"

namespace atlas {

/// Penalty contact constants (Warp's names): normal stiffness, normal damping, friction
/// stiffness, Coulomb coefficient.
struct ContactMaterial {
  double ke = 1e5;  ///< N/m
  double kd = 1e3;  ///< N s/m
  double kf = 1e3;  ///< N s/m
  double mu = 0.5;  ///< Coulomb friction coefficient (no unit)
};

/// Everything a profile fixes about the physics; dt and T stay run settings.
struct PhysicsProfile {
  std::string name;
  MassConvention mass = MassConvention::kAtlas3d;
  ContactMaterial material;
  double thickness = 1e-5;        ///< shape thickness subtracted from each contact distance, m
  double angular_damping = 0.05;  ///< 1/s, applied after the rotation update
  double density = 1000;          ///< kg/m^3
  double gravity = 9.81;          ///< m/s^2, along -z
  /// The stable-step fallback (docs/protocol.md §2.9): a run at a fixed step that is flagged
  /// integration_unstable runs again at the body's stable step (PlacedBody::stable_dt), and says
  /// so. false: the run stays flagged, without a verdict (the authors' run as it was).
  bool stable_step_fallback = true;
};

/// The profile called `name`: "atlas3d", "atlas3d-paper-params" or "exact".
/// Throws std::invalid_argument naming the known profiles for any other name.
PhysicsProfile physics_profile(const std::string& name);

/// The step a profile's runs take unless told otherwise, s: 0 ("each body's stable step") for
/// the exact mass convention, the authors' 1e-3 otherwise. evaluate, run and the methods' checks
/// take it from here.
double default_step(const PhysicsProfile& profile);

/// The names physics_profile accepts.
std::vector<std::string> physics_profile_names();

}  // namespace atlas
