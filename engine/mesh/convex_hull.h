// The 3-D convex hull of a point set (Qhull), as facet planes, and the points near its surface.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "engine/mesh/point_clusters.h"

namespace atlas {

/// Facet planes n . x + offset = 0 (outward unit normals) and the points that are hull vertices.
///   normals  #H by 3, offsets  #H, vertices  indices into the input points
struct ConvexHull {
  Eigen::MatrixX3d normals;
  Eigen::VectorXd offsets;
  std::vector<int> vertices;
};

/// The convex hull of the rows of `P` (#P by 3). Throws std::runtime_error for a flat or
/// degenerate point set, which has no 3-D hull.
ConvexHull convex_hull(const Eigen::MatrixX3d& P);

/// Indices, ascending, of the rows of `P` within distance `band` of the hull's surface. A point
/// farther inside than `band` is at least `band` above any supporting plane, so it cannot touch a
/// plane the body penetrates by less than `band`. `layout`, when given, is the clustering of P's
/// rows the test culls with: one of as many points (from an earlier call on moved points) is
/// refit and used, anything else is replaced by a new one. The result does not depend on it.
std::vector<int> points_near_hull(const Eigen::MatrixX3d& P, const ConvexHull& hull, double band,
                                  ClusterHierarchy* layout = nullptr);

/// The 2-D convex hull of the rows of `Q` (#Q by 2), counter-clockwise, collinear points dropped.
std::vector<int> convex_hull_2d(const Eigen::MatrixX2d& Q);

}  // namespace atlas
