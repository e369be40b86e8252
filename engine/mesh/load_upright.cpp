#include "engine/mesh/load_upright.h"

#include "engine/mesh/boundary_loops.h"
#include "engine/mesh/load_mesh.h"
#include "engine/mesh/mesh_error.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/up_axis.h"

namespace atlas {

Eigen::Vector3d atlas3d_centroid_point(const Mesh& mesh) {
  const Eigen::Vector3d about =
      boundary_loops(mesh.F).empty() ? Eigen::Vector3d(mesh.V.colwise().mean().transpose()) : mesh.centroid_origin;
  return {about.x(), about.y(), mesh.V.col(2).minCoeff()};
}

void make_upright(Mesh& mesh, const std::string& up, MassConvention convention, double extent) {
  orient_z_up(mesh, up);
  if (extent > 0) {
    const double side = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).maxCoeff();
    if (!(side > 0)) throw MeshError(mesh.source, "has zero size, cannot be scaled");
    // Scaled about the origin (the file's origin stays where it is), in the order that keeps the
    // shape's precision: the offsets from the mean first, then the scaled mean. Adding back the
    // unscaled mean would collapse a 1e30-sized mesh scaled to 1 m onto one point.
    const double s = extent / side;
    const Eigen::RowVector3d mean = mesh.V.colwise().mean();
    mesh.V = ((mesh.V.rowwise() - mean) * s).rowwise() + mean * s;
    mesh.centroid_origin = (mesh.centroid_origin - mean.transpose()) * s + mean.transpose() * s;
  }
  // The atlas3d centroid's point (docs/protocol.md §2.3): Atlas3D's code turns the generated vertices upright and
  // lifts them so the lowest is at z = 0, then takes the centroid about the origin; on an exported
  // mesh that is the ground point under the file's origin. A closed surface's centroid does not
  // depend on the point, so there the vertex mean's ground point is taken, which keeps precision
  // for files far from their origin.
  mesh.centroid_origin = atlas3d_centroid_point(mesh);
  place_upright(mesh, mass_properties(mesh, convention, 1.0).com);
}

void to_atlas3d_frame(Mesh& m) {
  const Eigen::RowVector3d shift(m.centroid_origin.x(), m.centroid_origin.y(), 0.0);
  m.V.rowwise() -= shift;
  m.centroid_origin -= shift.transpose();
}

Mesh load_upright(const std::string& path, const std::string& up, MassConvention convention, double extent) {
  Mesh mesh = load_mesh(path);
  make_upright(mesh, up, convention, extent);
  return mesh;
}

}  // namespace atlas
