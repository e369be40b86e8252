// Area-weighted random points on a triangle surface, the same on every platform for a seed: the
// fidelity measures (surface distance, DSO's geometry metrics) sample surfaces this way.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Where a sample lies: a row of the triangle list and barycentric (u, v) on it.
struct SurfacePlace {
  Eigen::Index triangle;
  double u, v;
};

/// The triangles of `m` with positive area, as rows of vertex indices (zero-area ones are neither
/// sampled nor measured to). Throws std::invalid_argument naming m.source and `purpose` when none has.
Eigen::MatrixX3i positive_area_triangles(const Mesh& m, const std::string& purpose);

/// `n` places on the triangles `tris` (rows of vertex indices into V), each triangle drawn with
/// probability proportional to its area and (u, v) uniform on it, from a 64-bit Mersenne Twister
/// seeded with `seed` (its own mapping to [0, 1), so the same on every platform). `tris` must have
/// a triangle of positive area.
std::vector<SurfacePlace> area_weighted_places(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& tris, int n,
                                               std::uint64_t seed);

/// The point at place `s` on triangle row s.triangle of `tris` over the vertices V.
Eigen::Vector3d point_at(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& tris, const SurfacePlace& s);

}  // namespace atlas
