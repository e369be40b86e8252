// Building simulation models of test solids in a few lines.
#pragma once

#include "engine/mesh/place_upright.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/simulate.h"
#include "tests/support/shapes.h"

namespace atlas::test {

/// `m` placed upright by its exact centre of mass.
inline Mesh placed(Mesh m) {
  place_upright(m, exact_mass_properties(m.V, m.F, 1000).com);
  return m;
}

/// The model of `m` as it lies, in the named profile, on the ground plane.
inline SimModel<double> model_of(const Mesh& m, const std::string& profile = "atlas3d",
                                 ContactSet contacts = ContactSet::kAll) {
  const PhysicsProfile p = physics_profile(profile);
  return build_sim_model(m, mass_properties(m, p.mass, p.density), p, ground_plane(), contacts, default_hull_band(m));
}

}  // namespace atlas::test
