// Mass properties in one of the harness's two named conventions (SPEC §2).
#pragma once

#include "mesh/mass_properties.h"
#include "mesh/mesh.h"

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

}  // namespace atlas
