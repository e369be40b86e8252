#include "engine/mesh/save_obj.h"

#include <cstdio>

#include "engine/io/write_atomic.h"

namespace atlas {

std::string obj_text(const Mesh& mesh) {
  std::string out;
  out.reserve(static_cast<size_t>(mesh.V.rows()) * 60 + static_cast<size_t>(mesh.F.rows()) * 30);
  char line[160];
  out += "# written by atlas-bench\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
    out += line;
  }
  const bool uv = mesh.UV.rows() == mesh.V.rows() && mesh.UV.rows() > 0;
  for (Eigen::Index i = 0; uv && i < mesh.UV.rows(); ++i) {
    std::snprintf(line, sizeof line, "vt %.17g %.17g\n", mesh.UV(i, 0), mesh.UV(i, 1));
    out += line;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0) + 1, b = mesh.F(f, 1) + 1, c = mesh.F(f, 2) + 1;
    if (uv)
      std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\n", a, a, b, b, c, c);
    else
      std::snprintf(line, sizeof line, "f %d %d %d\n", a, b, c);
    out += line;
  }
  return out;
}

void save_obj(const Mesh& mesh, const std::string& path) { write_file_atomic(path, obj_text(mesh)); }

}  // namespace atlas
