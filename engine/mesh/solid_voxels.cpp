#include "engine/mesh/solid_voxels.h"

#include <algorithm>
#include <cmath>

namespace atlas {

SolidVoxels solid_voxels(const Mesh& mesh, int resolution) {
  SolidVoxels g;
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(), hi = mesh.V.colwise().maxCoeff().transpose();
  g.size = (hi - lo).maxCoeff() / resolution;
  g.origin = lo - Eigen::Vector3d::Constant(g.size);
  g.nx = int(std::ceil((hi.x() - lo.x()) / g.size)) + 2;
  g.ny = int(std::ceil((hi.y() - lo.y()) / g.size)) + 2;
  g.nz = int(std::ceil((hi.z() - lo.z()) / g.size)) + 2;
  g.inside.assign(size_t(g.nx) * size_t(g.ny) * size_t(g.nz), 0);
  // Each column's line, nudged off the lattice so that it meets no vertex or edge.
  const double nudge_x = 1e-7 * std::sqrt(2.0), nudge_y = 1e-7 * std::sqrt(3.0);
  auto line_x = [&](int i) { return g.origin.x() + g.size * (i + 0.5 + nudge_x); };
  auto line_y = [&](int j) { return g.origin.y() + g.size * (j + 0.5 + nudge_y); };
  std::vector<std::vector<double>> crossings(size_t(g.nx) * size_t(g.ny));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (det == 0) continue;  // seen edge-on from above: the lines miss it
    const int i0 = std::max(0, int(std::floor((std::min({a.x(), b.x(), c.x()}) - g.origin.x()) / g.size - 0.5)));
    const int i1 = std::min(g.nx - 1, int(std::ceil((std::max({a.x(), b.x(), c.x()}) - g.origin.x()) / g.size - 0.5)));
    const int j0 = std::max(0, int(std::floor((std::min({a.y(), b.y(), c.y()}) - g.origin.y()) / g.size - 0.5)));
    const int j1 = std::min(g.ny - 1, int(std::ceil((std::max({a.y(), b.y(), c.y()}) - g.origin.y()) / g.size - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double x = line_x(i), y = line_y(j);
        // Barycentric coordinates of (x, y) in the triangle's shadow.
        const double u = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / det;
        const double v = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / det;
        const double w = 1 - u - v;
        if (u < 0 || v < 0 || w < 0) continue;
        crossings[size_t(j) * size_t(g.nx) + size_t(i)].push_back(u * a.z() + v * b.z() + w * c.z());
      }
  }
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      std::vector<double>& z = crossings[size_t(j) * size_t(g.nx) + size_t(i)];
      std::sort(z.begin(), z.end());
      for (size_t p = 0; p + 1 < z.size(); p += 2)
        for (int k = 0; k < g.nz; ++k) {
          const double zc = g.origin.z() + g.size * (k + 0.5);
          if (zc > z[p] && zc < z[p + 1]) g.inside[g.at(i, j, k)] = 1;
        }
    }
  return g;
}

}  // namespace atlas
