// From a placed mesh and a physics profile to the constant simulation model.
#pragma once

#include <string>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/mesh/point_clusters.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "engine/sim/sim_model.h"

namespace atlas {

/// Which mesh vertices are contact candidates.
enum class ContactSet {
  kAll,   ///< every vertex (what Warp does)
  kHull,  ///< vertices within `hull_band` of the convex hull's surface
  kAuto,  ///< kHull where the platform allows it (planes), else kAll
};

/// Parses "all", "hull" or "auto"; throws std::invalid_argument otherwise.
ContactSet parse_contact_set(const std::string& text);

/// The model of `mesh` (in its placed pose: the body frame is the mesh frame) on `platform`.
/// `hull_band` is how far inside the hull surface a vertex may lie and still be a candidate (m);
/// SimModel::contacts records the set actually used. Throws MeshError for a body with no mass.
/// `layout`, when every vertex is a candidate, is the candidates' clustering kept from an earlier
/// call on the same vertices (moved, as a refinement moves them): it is refit around this call's
/// positions instead of cut anew, and left holding this call's clustering (an empty one is filled).
/// The forces, and so every trajectory, do not depend on it; a hull-band model ignores it.
SimModel<double> build_sim_model(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                                 const Platform& platform, ContactSet contacts, double hull_band,
                                 ClusterHierarchy* layout = nullptr);

}  // namespace atlas
