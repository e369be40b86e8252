#include "engine/mesh/convention_mass_properties.h"

#include "engine/mesh/boundary_loops.h"

namespace atlas {

MassProperties mass_properties(const Mesh& mesh, MassConvention convention, double density) {
  if (convention == MassConvention::kAtlas3d)
    return atlas3d_mass_properties(mesh.V, mesh.F, density, mesh.centroid_origin);
  if (boundary_loops(mesh.F).empty()) return exact_mass_properties(mesh.V, mesh.F, density);
  int capped = 0;
  const Mesh solid = cap_boundary_loops(mesh, &capped);
  MassProperties mp = exact_mass_properties(solid.V, solid.F, density);
  mp.capped_loops = capped;
  return mp;
}

double enclosed_volume(const Mesh& mesh) { return mass_properties(mesh, MassConvention::kExact, 1.0).volume; }

}  // namespace atlas
