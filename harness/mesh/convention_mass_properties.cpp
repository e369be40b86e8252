#include "mesh/convention_mass_properties.h"

namespace atlas {

MassProperties mass_properties(const Mesh& mesh, MassConvention convention, double density) {
  return convention == MassConvention::kExact ? exact_mass_properties(mesh.V, mesh.F, density)
                                              : atlas3d_mass_properties(mesh.V, mesh.F, density);
}

}  // namespace atlas
