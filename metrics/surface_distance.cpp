#include "metrics/surface_distance.h"

#include "render/embree_scene.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace atlas {
namespace {

/// The triangles of m with positive area, as rows of indices (zero-area ones are no targets).
Eigen::MatrixX3i triangles(const Mesh& m) {
  Eigen::MatrixX3i t(m.F.rows(), 3);
  Eigen::Index n = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    if ((b - a).cross(c - a).squaredNorm() > 0) t.row(n++) = m.F.row(f);
  }
  if (n == 0) throw std::invalid_argument(m.source + ": no triangle of positive area to measure distances to");
  t.conservativeResize(n, 3);
  return t;
}

/// The vertices of m and `n` area-weighted uniform points on its triangles `tris`.
std::vector<Eigen::Vector3d> samples(const Mesh& m, const Eigen::MatrixX3i& tris, int n, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(m.V.rows() + n);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.push_back(m.V.row(i).transpose());
  std::vector<double> cumulative(tris.rows());
  double total = 0;
  for (Eigen::Index f = 0; f < tris.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(tris(f, 0)), b = m.V.row(tris(f, 1)), c = m.V.row(tris(f, 2));
    cumulative[f] = total += 0.5 * (b - a).cross(c - a).norm();
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };  // own mapping: same on every platform
  for (int k = 0; k < n; ++k) {
    const double pick = uniform() * total;
    const size_t f = std::min(size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
                              size_t(tris.rows()) - 1);
    double u = uniform(), v = uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Eigen::Vector3d a = m.V.row(tris(f, 0)), b = m.V.row(tris(f, 1)), c = m.V.row(tris(f, 2));
    out.push_back(a + u * (b - a) + v * (c - a));
  }
  return out;
}

/// Mean and max distance from points p to the surface of `scene`.
std::pair<double, double> one_way(const std::vector<Eigen::Vector3d>& p, const EmbreeScene& scene) {
  double sum = 0, mx = 0;
  for (const Eigen::Vector3d& q : p) {
    const double d = scene.closest(q).distance;
    sum += d;
    mx = std::max(mx, d);
  }
  return {sum / double(p.size()), mx};
}

}  // namespace

struct SurfaceReference::Impl {
  SurfaceDistanceSettings settings;
  std::unique_ptr<EmbreeScene> scene;
  std::vector<Eigen::Vector3d> samples;
  double diagonal = 0;
};

SurfaceReference::SurfaceReference(const Mesh& a, const SurfaceDistanceSettings& s) : impl_(std::make_unique<Impl>()) {
  impl_->settings = s;
  const Eigen::MatrixX3i tris = triangles(a);
  impl_->scene = std::make_unique<EmbreeScene>(a.V, tris);
  impl_->samples = samples(a, tris, s.samples, s.seed);
  impl_->diagonal = (a.V.colwise().maxCoeff() - a.V.colwise().minCoeff()).norm();
}

SurfaceReference::~SurfaceReference() = default;

SurfaceDistance SurfaceReference::distance_to(const Mesh& b) const {
  const Eigen::MatrixX3i tb = triangles(b);
  const EmbreeScene scene_b(b.V, tb);
  SurfaceDistance out;
  std::tie(out.a_to_b_mean, out.a_to_b_max) = one_way(impl_->samples, scene_b);
  std::tie(out.b_to_a_mean, out.b_to_a_max) = one_way(samples(b, tb, impl_->settings.samples, impl_->settings.seed + 1), *impl_->scene);
  out.chamfer = 0.5 * (out.a_to_b_mean + out.b_to_a_mean);
  out.hausdorff = std::max(out.a_to_b_max, out.b_to_a_max);
  out.diagonal = impl_->diagonal;
  return out;
}

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SurfaceDistanceSettings& s) {
  return SurfaceReference(a, s).distance_to(b);
}

}  // namespace atlas
