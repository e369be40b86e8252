#include "metrics/surface_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace atlas {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 point(const Mesh& m, int i) { return {m.V(i, 0), m.V(i, 1), m.V(i, 2)}; }

/// The triangles of m with positive area (CGAL's distance queries need non-degenerate ones).
Triangles triangles(const Mesh& m) {
  Triangles t;
  t.reserve(m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    K::Triangle_3 tri(point(m, m.F(f, 0)), point(m, m.F(f, 1)), point(m, m.F(f, 2)));
    if (!tri.is_degenerate() && tri.squared_area() > 0) t.push_back(tri);
  }
  if (t.empty()) throw std::invalid_argument(m.source + ": no triangle of positive area to measure distances to");
  return t;
}

/// The vertices of m and `n` area-weighted uniform points on its triangles.
std::vector<K::Point_3> samples(const Mesh& m, const Triangles& tris, int n, std::uint64_t seed) {
  std::vector<K::Point_3> out;
  out.reserve(m.V.rows() + n);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.push_back(point(m, static_cast<int>(i)));
  std::vector<double> cumulative(tris.size());
  double total = 0;
  for (size_t f = 0; f < tris.size(); ++f) cumulative[f] = total += std::sqrt(tris[f].squared_area());
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };  // own mapping: same on every platform
  for (int k = 0; k < n; ++k) {
    const double pick = uniform() * total;
    const size_t f = std::min(size_t(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin()),
                              tris.size() - 1);
    double u = uniform(), v = uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const K::Triangle_3& t = tris[f];
    out.push_back(t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]));
  }
  return out;
}

/// Mean and max distance from points p to the surface of `tree`.
std::pair<double, double> one_way(const std::vector<K::Point_3>& p, const Tree& tree) {
  double sum = 0, mx = 0;
  for (const K::Point_3& q : p) {
    const double d = std::sqrt(tree.squared_distance(q));
    sum += d;
    mx = std::max(mx, d);
  }
  return {sum / double(p.size()), mx};
}

}  // namespace

struct SurfaceReference::Impl {
  SurfaceDistanceSettings settings;
  Triangles triangles;
  Tree tree;
  std::vector<K::Point_3> samples;
  double diagonal = 0;
};

SurfaceReference::SurfaceReference(const Mesh& a, const SurfaceDistanceSettings& s) : impl_(std::make_unique<Impl>()) {
  impl_->settings = s;
  impl_->triangles = triangles(a);
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->samples = samples(a, impl_->triangles, s.samples, s.seed);
  impl_->diagonal = (a.V.colwise().maxCoeff() - a.V.colwise().minCoeff()).norm();
}

SurfaceReference::~SurfaceReference() = default;

SurfaceDistance SurfaceReference::distance_to(const Mesh& b) const {
  const Triangles tb = triangles(b);
  Tree tree_b(tb.begin(), tb.end());
  tree_b.accelerate_distance_queries();
  SurfaceDistance out;
  std::tie(out.a_to_b_mean, out.a_to_b_max) = one_way(impl_->samples, tree_b);
  std::tie(out.b_to_a_mean, out.b_to_a_max) = one_way(samples(b, tb, impl_->settings.samples, impl_->settings.seed + 1), impl_->tree);
  out.chamfer = 0.5 * (out.a_to_b_mean + out.b_to_a_mean);
  out.hausdorff = std::max(out.a_to_b_max, out.b_to_a_max);
  out.diagonal = impl_->diagonal;
  return out;
}

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SurfaceDistanceSettings& s) {
  return SurfaceReference(a, s).distance_to(b);
}

}  // namespace atlas
