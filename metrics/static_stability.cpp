#include "metrics/static_stability.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/mesh/convex_hull.h"

namespace atlas {
namespace {

// Distance from point p to the segment a-b.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

std::vector<Eigen::Index> support_corners(const Eigen::MatrixX3d& V, double tolerance) {
  const double zmin = V.col(2).minCoeff();
  std::vector<Eigen::Index> low;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (V(i, 2) <= zmin + tolerance) low.push_back(i);
  Eigen::MatrixX2d Q(static_cast<Eigen::Index>(low.size()), 2);
  for (size_t k = 0; k < low.size(); ++k) Q.row(static_cast<Eigen::Index>(k)) = V.row(low[k]).head<2>();
  std::vector<Eigen::Index> corners;
  for (int idx : convex_hull_2d(Q)) corners.push_back(low[static_cast<size_t>(idx)]);
  return corners;
}

StaticStability static_stability(const Eigen::MatrixX3d& V, const Eigen::Vector3d& com, double tolerance) {
  StaticStability out;
  out.com_height = com.z() - V.col(2).minCoeff();
  for (Eigen::Index i : support_corners(V, tolerance)) out.support_polygon.push_back(V.row(i).head<2>().transpose());

  const Eigen::Vector2d c = com.head<2>();
  const auto& P = out.support_polygon;
  const size_t n = P.size();
  const double h = std::max(out.com_height, 1e-12);
  if (n < 3) {
    double dist = n == 1 ? (P[0] - c).norm() : segment_distance(c, P[0], P[1]);
    out.margin_rad = -std::atan(dist / h);
    out.standable = false;
    return out;
  }
  bool inside = true;
  double edge_min = std::numeric_limits<double>::infinity();  // distance to the nearest edge line
  double outside_dist = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = P[i], b = P[(i + 1) % n];
    const Eigen::Vector2d e = b - a;
    const double signed_dist = (e.x() * (c.y() - a.y()) - e.y() * (c.x() - a.x())) / e.norm();  // > 0: inner side
    if (signed_dist <= 0) inside = false;
    edge_min = std::min(edge_min, signed_dist);
    outside_dist = std::min(outside_dist, segment_distance(c, a, b));
  }
  out.standable = inside;
  out.margin_rad = inside ? std::atan(edge_min / h) : -std::atan(outside_dist / h);
  return out;
}

StaticStability static_stability_in_band(const Eigen::MatrixX3d& V, const Eigen::Vector3d& com, double fraction) {
  const double height = V.col(2).maxCoeff() - V.col(2).minCoeff();
  return static_stability(V, com, fraction * height);
}

}  // namespace atlas
