// The boundary of an open surface: its loops of edges that only one triangle uses, and the solid
// that capping each loop gives (what profile `exact` weighs an open surface as).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The boundary loops of F: each loop is its vertices in the order of the triangles' own edges
/// (a -> b as a triangle runs it, so the hole is on the right-hand side seen from outside). An
/// edge counts when exactly one triangle has it, in either direction. Closed surfaces give none.
/// F's indices are non-negative (as every loader and Mesh check leaves them). O(#F).
std::vector<std::vector<int>> boundary_loops(const Eigen::MatrixX3i& F);

/// `mesh` with every boundary loop of three or more vertices closed by a fan of triangles from a
/// new vertex at the loop's vertex mean, wound against the loop so the cap faces outwards.
/// `*capped` (when set) receives how many loops were closed.
Mesh cap_boundary_loops(const Mesh& mesh, int* capped = nullptr);

}  // namespace atlas
