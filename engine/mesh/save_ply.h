// Writing a mesh as ASCII PLY with full double precision, vertex order and UVs kept.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The PLY text of `mesh`: double x y z (17 significant digits), double u v when it has UVs
/// (Assimp reads them as texture coordinates), and triangle faces as vertex_indices lists.
std::string ply_text(const Mesh& mesh);

/// Writes ply_text(mesh) to `path` atomically.
void save_ply(const Mesh& mesh, const std::string& path);

}  // namespace atlas
