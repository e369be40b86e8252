// Upright placement (docs/protocol.md §1.3): lowest vertex on z = 0, centre of mass above the origin.
#pragma once

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Translates `mesh` (already z-up) so its lowest vertex is at z = 0 and the point `com` is above
/// the origin in x and y (centroid_origin moves with it). Returns the translation applied.
Eigen::Vector3d place_upright(Mesh& mesh, const Eigen::Vector3d& com);

}  // namespace atlas
