#include "engine/mesh/flatten_below.h"

namespace atlas {

Mesh flatten_below(const Mesh& mesh, double plane_z, int* raised) {
  Mesh out = mesh;
  int n = 0;
  for (Eigen::Index i = 0; i < out.V.rows(); ++i)
    if (out.V(i, 2) < plane_z) {
      out.V(i, 2) = plane_z;
      ++n;
    }
  if (raised != nullptr) *raised = n;
  return out;
}

}  // namespace atlas
