#include "engine/mesh/place_upright.h"

namespace atlas {

Eigen::Vector3d place_upright(Mesh& mesh, const Eigen::Vector3d& com) {
  const Eigen::Vector3d t(-com.x(), -com.y(), -mesh.V.col(2).minCoeff());
  mesh.V.rowwise() += t.transpose();
  mesh.centroid_origin += t;
  return t;
}

}  // namespace atlas
