// Midpoint subdivision: the same surface with more vertices, so that a refinement can move a coarse
// mesh locally.
#pragma once

#include "engine/mesh/mesh.h"

namespace atlas {

/// Splits every triangle of `mesh` into four at its edge midpoints, `levels` times. The surface is
/// unchanged (every new vertex lies on an old edge); the input's vertices keep their indices and the
/// midpoints are appended, one per distinct edge (vertex pair) in order of first use; UVs and
/// colours of a midpoint are its edge's means. Faces: 4^levels times as many, each old face's four
/// children in a row (the corner ones first, in the face's corner order, then the middle one),
/// winding kept. Throws std::invalid_argument for levels < 0.
Mesh subdivide_midpoint(const Mesh& mesh, int levels);

/// The fewest levels (at most `max_levels`) after which `mesh` has at least `vertices` vertices;
/// 0 when it has them already. A level adds one vertex per distinct edge.
int subdivision_levels_for(const Mesh& mesh, long vertices, int max_levels = 4);

}  // namespace atlas
