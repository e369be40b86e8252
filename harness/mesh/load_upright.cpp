#include "mesh/load_upright.h"

#include "mesh/load_mesh.h"
#include "mesh/mesh_error.h"
#include "mesh/place_upright.h"
#include "mesh/up_axis.h"

namespace atlas {

Mesh load_upright(const std::string& path, const std::string& up, MassConvention convention, double extent) {
  Mesh mesh = load_mesh(path);
  orient_z_up(mesh, up);
  if (extent > 0) {
    const double side = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).maxCoeff();
    if (!(side > 0)) throw MeshError(path, "has zero size, cannot be scaled");
    const Eigen::RowVector3d mean = mesh.V.colwise().mean();
    mesh.V = ((mesh.V.rowwise() - mean) * (extent / side)).rowwise() + mean;
  }
  // Centre on the vertex mean first, so the Atlas3D centroid (taken about the origin) is computed
  // in the same frame however far from the origin the file put the mesh.
  const Eigen::Vector3d mean = mesh.V.colwise().mean().transpose();
  place_upright(mesh, mean);
  place_upright(mesh, mass_properties(mesh, convention, 1.0).com);
  return mesh;
}

}  // namespace atlas
