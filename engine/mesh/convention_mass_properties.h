// Mass properties in one of the harness's two named conventions (docs/protocol.md §2.6).
#pragma once

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"

namespace atlas {

/// How a body's mass properties are computed.
enum class MassConvention {
  kExact,    ///< signed divergence-theorem integrals (physically correct); an open surface is
             ///< weighed as the solid that cap_boundary_loops closes
  kAtlas3d,  ///< Warp 1.0.2's mesh inertia with Atlas3D's signed-volume centre of mass
};

/// The mass properties of `mesh` under `convention` at `density` (kg/m^3): the one body model
/// every path of the harness uses (the atlas3d centroid is taken about mesh.centroid_origin).
MassProperties mass_properties(const Mesh& mesh, MassConvention convention, double density);

/// The volume the surface encloses, m^3: the exact convention's (divergence theorem; an open
/// surface as the solid its capped loops close). The one definition every record's `volume` and
/// every volume change use; the atlas3d convention's own count (Warp's unsigned tetrahedra about
/// the vertex mean, which far-apart parts inflate) is what its mass is made of, not a volume.
double enclosed_volume(const Mesh& mesh);

}  // namespace atlas
