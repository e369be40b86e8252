// Writing a mesh as Wavefront OBJ with full double precision, vertex order and UVs kept.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The OBJ text of `mesh`: v lines (17 significant digits), vt lines when it has UVs, f lines.
std::string obj_text(const Mesh& mesh);

/// Writes obj_text(mesh) to `path` atomically.
void save_obj(const Mesh& mesh, const std::string& path);

}  // namespace atlas
