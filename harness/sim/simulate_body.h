// Simulating a mesh from rest in its given pose, with the hull shortcut checked after the fact.
#pragma once

#include "mesh/mass_properties.h"
#include "mesh/mesh.h"
#include "sim/build_sim_model.h"
#include "sim/simulate.h"

namespace atlas {

/// A finished run and the contact set it used.
struct BodyRun {
  SimModel<double> model;
  Trajectory trajectory;
  bool hull_fallback = false;  ///< the hull set was abandoned because the body sank deeper than its band
};

/// The default hull band for a mesh: 1 % of its bounding-box diagonal.
double default_hull_band(const Mesh& mesh);

/// Builds the model of `mesh` on `platform` and simulates it from rest. When the hull set is used
/// and the body ever penetrates deeper than the band (so a vertex left out might have touched),
/// the run is repeated with every vertex, so the result is always that of the all-vertex set.
BodyRun simulate_body(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                      const Platform& platform, ContactSet contacts, const SimSettings& settings);

}  // namespace atlas
