// Writing a mesh in the format its file name asks for: OBJ, PLY or GLB.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Writes `mesh` to `path` atomically as OBJ (.obj), PLY (.ply) or GLB (.glb), by the extension
/// (any case), keeping vertex order, faces and UVs. Throws std::invalid_argument naming the file
/// for another extension, std::runtime_error naming it when the write fails.
void save_mesh(const Mesh& mesh, const std::string& path);

/// Throws std::invalid_argument naming `path` unless save_mesh can write its extension, so a
/// caller can refuse a bad output name before doing any work.
void check_saveable(const std::string& path);

}  // namespace atlas
