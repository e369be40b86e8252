// The inside of a closed surface on a regular grid: which voxel centres the surface encloses, found
// column by column from where a vertical line through each column crosses the triangles (parity).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// A box of nx x ny x nz cubic voxels of edge `size` from `origin` (the corner of voxel 0, 0, 0).
struct SolidVoxels {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double size = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<char> inside;  ///< per voxel, x fastest: its centre is enclosed

  /// The flat index of voxel (i, j, k).
  size_t at(int i, int j, int k) const { return (size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i); }
  /// The centre of voxel (i, j, k).
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin + size * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
};

/// Voxelises the solid `mesh` encloses at `resolution` voxels along its longest side (a one-voxel
/// margin around it). A centre is inside when the vertical line through it crosses the surface an
/// odd number of times below it (closed surfaces; the columns are offset by a tiny irrational
/// fraction so no line runs through a vertex or an edge).
SolidVoxels solid_voxels(const Mesh& mesh, int resolution);

}  // namespace atlas
