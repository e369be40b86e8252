#include "engine/mesh/save_ply.h"

#include <cstdio>

#include "engine/io/write_atomic.h"

namespace atlas {

std::string ply_text(const Mesh& mesh) {
  const bool uv = mesh.UV.rows() == mesh.V.rows() && mesh.UV.rows() > 0;
  std::string out = "ply\nformat ascii 1.0\ncomment written by atlas-bench\n";
  out += "element vertex " + std::to_string(mesh.V.rows()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (uv) out += "property double u\nproperty double v\n";
  out += "element face " + std::to_string(mesh.F.rows()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + static_cast<size_t>(mesh.V.rows()) * (uv ? 100 : 64) +
              static_cast<size_t>(mesh.F.rows()) * 24);
  char line[200];
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    if (uv)
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2),
                    mesh.UV(i, 0), mesh.UV(i, 1));
    else
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
    out += line;
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    std::snprintf(line, sizeof line, "3 %d %d %d\n", mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2));
    out += line;
  }
  return out;
}

void save_ply(const Mesh& mesh, const std::string& path) { write_file_atomic(path, ply_text(mesh)); }

}  // namespace atlas
