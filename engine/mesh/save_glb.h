// Writing a mesh as binary glTF 2.0 (GLB) through Assimp's exporter, vertex order and UVs kept.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The GLB bytes of `mesh`: one mesh, one default material, TEXCOORD_0 when it has UVs. glTF
/// stores positions as float32, so coordinates round to about 7 significant digits (the format's
/// limit; OBJ and PLY keep doubles). Throws std::runtime_error when Assimp cannot export.
std::string glb_bytes(const Mesh& mesh);

/// Writes glb_bytes(mesh) to `path` atomically.
void save_glb(const Mesh& mesh, const std::string& path);

}  // namespace atlas
