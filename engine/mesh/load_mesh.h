// Loading meshes from OBJ (with MTL and UVs), PLY, OFF, STL and glTF/GLB through Assimp.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Reads every triangle of every mesh in `path` (node transforms applied) into one Mesh. OBJ files
/// go through load_obj (file vertex order and double precision kept); the other formats through
/// Assimp, which joins identical vertices and reads float32.
/// Throws MeshError naming the file when it is missing, empty, truncated or unreadable, has no
/// triangles, or has non-finite coordinates.
Mesh load_mesh(const std::string& path);

}  // namespace atlas
