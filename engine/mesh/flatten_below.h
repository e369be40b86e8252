// A flattened base: every vertex below a horizontal plane raised onto it. The vertices keep their
// order and the faces, UVs and colours stay as they are, so the result is the same mesh with its
// bottom cap pressed flat (the faces under the plane lie in it).
#pragma once

#include "engine/mesh/mesh.h"

namespace atlas {

/// `mesh` (z up) with each vertex whose z is below `plane_z` moved up to z = plane_z, x and y kept.
/// `raised`, when given, receives how many vertices moved.
Mesh flatten_below(const Mesh& mesh, double plane_z, int* raised = nullptr);

}  // namespace atlas
