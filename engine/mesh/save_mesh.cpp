#include "engine/mesh/save_mesh.h"

#include <stdexcept>

#include "engine/mesh/file_extension.h"
#include "engine/mesh/save_glb.h"
#include "engine/mesh/save_obj.h"
#include "engine/mesh/save_ply.h"

namespace atlas {

void check_saveable(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != ".obj" && ext != ".ply" && ext != ".glb")
    throw std::invalid_argument(path + ": cannot write '" + ext + "' meshes (use .obj, .ply or .glb)");
}

void save_mesh(const Mesh& mesh, const std::string& path) {
  check_saveable(path);
  const std::string ext = lowercase_extension(path);
  if (ext == ".obj") return save_obj(mesh, path);
  if (ext == ".ply") return save_ply(mesh, path);
  return save_glb(mesh, path);
}

}  // namespace atlas
