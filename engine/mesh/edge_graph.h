// The edge graph of a triangle mesh, as the Laplacian-based terms read it.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace atlas {

/// Every mesh edge in both directions, (i, j) and (j, i), sorted and without repeats; edges of
/// degenerate corners (i == j) are left out.
///   F  #F by 3 triangles
std::vector<std::pair<int, int>> directed_edges(const Eigen::MatrixX3i& F);

}  // namespace atlas
