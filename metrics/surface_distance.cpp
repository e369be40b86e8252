#include "metrics/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "engine/mesh/surface_samples.h"
#include "engine/query/embree_scene.h"

namespace atlas {
namespace {

/// The triangles of m with positive area (zero-area ones are no targets).
Eigen::MatrixX3i triangles(const Mesh& m) { return positive_area_triangles(m, "to measure distances to"); }

/// The vertices of m, then `n` area-weighted uniform points on its triangles `tris`, and where each
/// of those points lies.
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<SurfacePlace> places;
};

SurfaceSamples samples(const Mesh& m, const Eigen::MatrixX3i& tris, int n, std::uint64_t seed) {
  SurfaceSamples out;
  out.points.reserve(m.V.rows() + n);
  out.places.reserve(n);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out.points.push_back(m.V.row(i).transpose());
  out.places = area_weighted_places(m.V, tris, n, seed);
  for (const SurfacePlace& s : out.places) out.points.push_back(point_at(m.V, tris, s));
  return out;
}

/// Whether every vertex of V is a corner of some row of `tris`.
bool every_vertex_on(const Eigen::MatrixX3i& tris, Eigen::Index vertices) {
  std::vector<char> used(size_t(vertices), 0);
  for (Eigen::Index k = 0; k < tris.size(); ++k) used[size_t(tris.data()[k])] = 1;
  return std::find(used.begin(), used.end(), 0) == used.end();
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
  SurfaceSamples samples;
  double diagonal = 0;
  Eigen::MatrixX3d V;    // a's vertices
  Eigen::MatrixX3i F;    // a's faces
  bool bounded = false;  // every face of a has positive area and every vertex lies on one
};

SurfaceReference::SurfaceReference(const Mesh& a, const SurfaceDistanceSettings& s) : impl_(std::make_unique<Impl>()) {
  impl_->settings = s;
  const Eigen::MatrixX3i tris = triangles(a);
  impl_->scene = std::make_unique<EmbreeScene>(a.V, tris);
  impl_->samples = samples(a, tris, s.samples, s.seed);
  impl_->diagonal = (a.V.colwise().maxCoeff() - a.V.colwise().minCoeff()).norm();
  impl_->V = a.V;
  impl_->F = a.F;
  impl_->bounded = tris.rows() == a.F.rows() && every_vertex_on(tris, a.V.rows());
}

SurfaceReference::~SurfaceReference() = default;

SurfaceDistance SurfaceReference::distance_to(const Mesh& b) const {
  const Eigen::MatrixX3i tb = triangles(b);
  const EmbreeScene scene_b(b.V, tb);
  SurfaceDistance out;
  std::tie(out.a_to_b_mean, out.a_to_b_max) = one_way(impl_->samples.points, scene_b);
  std::tie(out.b_to_a_mean, out.b_to_a_max) =
      one_way(samples(b, tb, impl_->settings.samples, impl_->settings.seed + 1).points, *impl_->scene);
  out.chamfer = 0.5 * (out.a_to_b_mean + out.b_to_a_mean);
  out.hausdorff = std::max(out.a_to_b_max, out.b_to_a_max);
  out.diagonal = impl_->diagonal;
  return out;
}

double SurfaceReference::chamfer_bound(const Mesh& b) const {
  const Impl& r = *impl_;
  if (!r.bounded || b.V.rows() != r.V.rows() || b.F.rows() != r.F.rows() || b.F != r.F)
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixX3i tb = triangles(b);
  if (tb.rows() != b.F.rows()) return std::numeric_limits<double>::infinity();  // a face of b has no area
  // Each sample's distance to the other surface is at most the distance to its counterpart there.
  // A vertex's counterpart is the same vertex; so both directions share the vertices' sum.
  double vertices = 0;
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) vertices += (b.V.row(i) - r.V.row(i)).norm();
  double a_to_b = vertices;
  for (size_t k = 0; k < r.samples.places.size(); ++k)
    a_to_b += (point_at(b.V, r.F, r.samples.places[k]) - r.samples.points[size_t(r.V.rows()) + k]).norm();
  const SurfaceSamples from_b = samples(b, tb, r.settings.samples, r.settings.seed + 1);
  double b_to_a = vertices;
  for (size_t k = 0; k < from_b.places.size(); ++k)
    b_to_a += (point_at(r.V, r.F, from_b.places[k]) - from_b.points[size_t(b.V.rows()) + k]).norm();
  const double count = double(r.samples.points.size());
  return 0.5 * (a_to_b / count + b_to_a / count);
}

SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SurfaceDistanceSettings& s) {
  return SurfaceReference(a, s).distance_to(b);
}

}  // namespace atlas
