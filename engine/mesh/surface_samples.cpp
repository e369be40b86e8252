#include "engine/mesh/surface_samples.h"

#include <algorithm>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>

namespace atlas {

Eigen::MatrixX3i positive_area_triangles(const Mesh& m, const std::string& purpose) {
  Eigen::MatrixX3i t(m.F.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if ((b - a).cross(c - a).squaredNorm() > 0) t.row(n++) = m.F.row(f);
  }
  if (n == 0) throw std::invalid_argument(m.source + ": no triangle of positive area " + purpose);
  t.conservativeResize(n, 3);
  return t;
}

std::vector<SurfacePlace> area_weighted_places(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& tris, int n,
                                               std::uint64_t seed) {
  std::vector<double> cumulative(size_t(tris.rows()));
  double total = 0;
  for (Eigen::Index f = 0; f < tris.rows(); ++f) {
    const Eigen::Vector3d a = V.row(tris(f, 0)), b = V.row(tris(f, 1)), c = V.row(tris(f, 2));
    cumulative[size_t(f)] = total += 0.5 * (b - a).cross(c - a).norm();
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  std::vector<SurfacePlace> out;
  out.reserve(size_t(std::max(n, 0)));
  for (int k = 0; k < n; ++k) {
    const double pick = uniform() * total;
    const size_t f = std::min(size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
                              size_t(tris.rows()) - 1);
    double u = uniform(), v = uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    out.push_back({Eigen::Index(f), u, v});
  }
  return out;
}

Eigen::Vector3d point_at(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& tris, const SurfacePlace& s) {
  const Eigen::Vector3d a = V.row(tris(s.triangle, 0)), b = V.row(tris(s.triangle, 1)), c = V.row(tris(s.triangle, 2));
  return a + s.u * (b - a) + s.v * (c - a);
}

}  // namespace atlas
