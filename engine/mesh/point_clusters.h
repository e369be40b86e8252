// Spatial clusters of points with bounding balls: the one acceleration structure the harness uses
// (contact culling in every step, hull-band queries when a model is built).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace atlas {

/// A ball holding the points order[begin, end) of a clustering.
struct PointCluster {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  int begin = 0;
  int end = 0;
};

/// Splits the points `ids` (rows of P, #P by 3) by recursive median cuts along the widest axis
/// until each cluster holds at most `leaf_size`; reorders `ids[begin, end)` so every cluster is a
/// contiguous range and appends the clusters, in range order, to `out`.
void cluster_points(const Eigen::MatrixX3d& P, std::vector<int>& ids, int begin, int end, int leaf_size,
                    std::vector<PointCluster>& out);

/// Two levels of clusters over the same ordering: `fine` leaves of at most `fine_size` points,
/// grouped into `coarse` balls of at most `coarse_size`; `fine_range[c]` is the [first, last) range
/// of `fine` inside `coarse[c]`.
struct ClusterHierarchy {
  std::vector<int> order;  ///< point indices, each cluster a contiguous range of it
  std::vector<PointCluster> coarse;
  std::vector<PointCluster> fine;
  std::vector<std::pair<int, int>> fine_range;
};

/// Builds the two-level clustering of the points `ids` (rows of P).
ClusterHierarchy cluster_hierarchy(const Eigen::MatrixX3d& P, std::vector<int> ids, int coarse_size, int fine_size);

/// Recomputes every ball of `h` (built by cluster_hierarchy for earlier positions of the same
/// points) around the points' positions in P, as cluster_hierarchy computes a ball, keeping the
/// order and the ranges: the balls hold their points again, only less tightly once they have
/// moved apart. For unmoved points the result is what cluster_hierarchy builds.
void refit_clusters(const Eigen::MatrixX3d& P, ClusterHierarchy& h);

}  // namespace atlas
