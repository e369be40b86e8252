// Triangulating a flat cap: closed loops in a plane (outer boundaries and the holes inside them)
// filled with triangles, as a plane cut of a solid leaves them.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace atlas {

/// Triangles covering the region inside an odd number of `loops` (each a closed polygon of 2-D
/// points, first point not repeated; any orientation; loops may nest, holes inside outer ones).
/// Each triangle holds (loop, point) indices of its corners, counter-clockwise in the plane.
/// Throws std::invalid_argument when loops cross one another or themselves.
std::vector<std::array<std::array<int, 2>, 3>> triangulate_cap(const std::vector<std::vector<Eigen::Vector2d>>& loops);

}  // namespace atlas
