// The triangle mesh every stage of the harness shares (libigl's data model).
#pragma once

#include <string>

#include <Eigen/Core>

namespace atlas {

/// A triangle mesh as loaded from a file, vertex order kept as the file gives it.
///   V   #V by 3  vertex positions (metres once scaled; z is up after orientation)
///   F   #F by 3  vertex indices of each triangle, counter-clockwise seen from outside
///   UV  #V by 2  texture coordinates, or 0 rows when the file has none
///   C   #V by 3  vertex colours in [0, 1], or 0 rows when the file has none
///   texture  the diffuse texture's path (an OBJ material's map_Kd), or empty; it is read only
///       by the renderer, which warns when it is missing
///   centroid_origin  the point the atlas3d convention's signed-volume centroid is taken about
///       (docs/protocol.md §2.3; it matters only for open surfaces). load_upright sets it; every placement moves
///       it with the vertices, so the body is the same whatever path placed the mesh.
struct Mesh {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Eigen::MatrixX2d UV;
  std::string source;  ///< the file it came from, for error messages
  Eigen::Vector3d centroid_origin = Eigen::Vector3d::Zero();
  Eigen::MatrixX3d C;
  std::string texture;
};

}  // namespace atlas
