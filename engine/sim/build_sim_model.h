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

/// The candidates' clustering a caller keeps from one model of a mesh to the next (a refinement's
/// iterates: the same vertices, moved), in the mesh's frame, with the positions it was last fit
/// around.
struct CandidateLayout {
  ClusterHierarchy clusters;
  Eigen::MatrixX3d fit_to;  ///< the vertices its balls were fit around; empty before the first fit
};

/// Fits `layout` around mesh.V: refits a clustering of as many points, builds one otherwise, and a
/// no-op when it already holds exactly these positions. build_sim_model calls it; a caller may call
/// it first, on another thread while the mass properties are weighed.
void fit_candidate_layout(const Mesh& mesh, CandidateLayout& layout);

/// The model of `mesh` (in its placed pose: the body frame is the mesh frame) on `platform`.
/// `hull_band` is how far inside the hull surface a vertex may lie and still be a candidate (m);
/// SimModel::contacts records the set actually used. Throws MeshError for a body with no mass.
/// `layout`, when every vertex is a candidate, is the candidates' clustering kept from an earlier
/// call on the same vertices (fit_candidate_layout: refit around this call's positions instead of
/// cut anew; an empty one is filled). The forces, and so every trajectory, do not depend on it; a
/// hull-band model ignores it.
SimModel<double> build_sim_model(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                                 const Platform& platform, ContactSet contacts, double hull_band,
                                 CandidateLayout* layout = nullptr);

}  // namespace atlas
