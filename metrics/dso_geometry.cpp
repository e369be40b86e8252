#include "metrics/dso_geometry.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include "engine/mesh/surface_samples.h"

namespace atlas {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;
using PointTree = nanoflann::KDTreeEigenMatrixAdaptor<Points, 3>;

/// `samples` area-weighted points on `m`, in the frame where its bounding box is centred at the
/// origin and its largest side is 1.
Points normalised_samples(const Mesh& m, int samples, std::uint64_t seed) {
  const Eigen::MatrixX3i tris = positive_area_triangles(m, "to sample (DSO geometry)");
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi);
  const double scale = 1.0 / (hi - lo).maxCoeff();
  Points out(samples, 3);
  const std::vector<SurfacePlace> places = area_weighted_places(m.V, tris, samples, seed);
  for (int k = 0; k < samples; ++k)
    out.row(k) = (point_at(m.V, tris, places[size_t(k)]).transpose() - centre) * scale;
  return out;
}

/// The distance from each row of `query` to its nearest row in the tree's points.
std::vector<double> nearest_distances(const PointTree& tree, const Points& query) {
  std::vector<double> d(size_t(query.rows()));
  for (Eigen::Index i = 0; i < query.rows(); ++i) {
    const Eigen::RowVector3d q = query.row(i);
    Eigen::Index index = 0;
    double squared = 0;
    tree.query(q.data(), 1, &index, &squared);
    d[size_t(i)] = std::sqrt(squared);
  }
  return d;
}

/// The correspondences of one ICP step: each source point with its nearest target point within
/// `threshold`, and the step's fitness (their share) and inlier RMSE.
struct Correspondences {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  double fitness = 0, rmse = 0;
};

Correspondences correspond(const PointTree& tree, const Points& source, double threshold) {
  Correspondences c;
  double sum = 0;
  for (Eigen::Index i = 0; i < source.rows(); ++i) {
    const Eigen::RowVector3d q = source.row(i);
    Eigen::Index index = 0;
    double squared = 0;
    tree.query(q.data(), 1, &index, &squared);
    if (squared < threshold * threshold) {
      c.pairs.emplace_back(i, index);
      sum += squared;
    }
  }
  if (!c.pairs.empty()) {
    c.fitness = double(c.pairs.size()) / double(source.rows());
    c.rmse = std::sqrt(sum / double(c.pairs.size()));
  }
  return c;
}

/// The least-squares rigid motion taking the pairs' source points onto their target points.
Eigen::Matrix4d rigid_fit(const Points& source, const Points& target, const Correspondences& c) {
  if (c.pairs.empty()) return Eigen::Matrix4d::Identity();
  Eigen::Matrix3Xd from(3, Eigen::Index(c.pairs.size())), to(3, Eigen::Index(c.pairs.size()));
  for (size_t k = 0; k < c.pairs.size(); ++k) {
    from.col(Eigen::Index(k)) = source.row(c.pairs[k].first).transpose();
    to.col(Eigen::Index(k)) = target.row(c.pairs[k].second).transpose();
  }
  return Eigen::umeyama(from, to, false);
}

}  // namespace

DsoGeometry dso_geometry(const Mesh& generated, const Mesh& reference, const DsoGeometrySettings& s) {
  Points gen = normalised_samples(generated, s.samples, s.seed);
  const Points ref = normalised_samples(reference, s.samples, s.seed + 1);
  const PointTree ref_tree(3, std::cref(ref));
  DsoGeometry out;
  Correspondences c = correspond(ref_tree, gen, s.icp_threshold);
  for (int it = 0; it < s.icp_iterations; ++it) {
    const Eigen::Matrix4d update = rigid_fit(gen, ref, c);
    gen = ((gen * update.topLeftCorner<3, 3>().transpose()).rowwise() +
           update.topRightCorner<3, 1>().transpose())
              .eval();
    ++out.icp_iterations;
    const Correspondences next = correspond(ref_tree, gen, s.icp_threshold);
    const bool settled =
        std::abs(next.fitness - c.fitness) < s.icp_tolerance && std::abs(next.rmse - c.rmse) < s.icp_tolerance;
    c = next;
    if (settled) break;
  }
  const PointTree gen_tree(3, std::cref(gen));
  const std::vector<double> gen_to_ref = nearest_distances(ref_tree, gen), ref_to_gen = nearest_distances(gen_tree, ref);
  auto within = [&](const std::vector<double>& d) {
    size_t k = 0;
    for (double x : d) k += x < s.tau ? 1 : 0;
    return double(k) / double(d.size());
  };
  auto mean = [](const std::vector<double>& d) {
    double sum = 0;
    for (double x : d) sum += x;
    return sum / double(d.size());
  };
  out.precision = within(gen_to_ref);
  out.recall = within(ref_to_gen);
  out.fscore = out.precision + out.recall > 0 ? 2 * out.precision * out.recall / (out.precision + out.recall) : 0;
  out.chamfer = 0.5 * (mean(gen_to_ref) + mean(ref_to_gen));
  return out;
}

}  // namespace atlas
