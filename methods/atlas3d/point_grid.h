// Nearest-point queries on a fixed point set through a uniform grid: the search behind the
// Chamfer fidelity term (rebuilt for the moving vertices every iteration, so it must be cheap).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace atlas {

/// A uniform grid over the points P (#P by 3) with about `per_cell` points per occupied cell.
class PointGrid {
 public:
  PointGrid() = default;
  /// Buckets P (copied) into cells; P must have at least one row.
  explicit PointGrid(const Eigen::MatrixX3d& P, double per_cell = 2.0);

  /// Index of the point of P nearest to q (ties: the lower index), exact.
  Eigen::Index nearest(const Eigen::Vector3d& q) const { return nearest(q, -1); }

  /// The same answer, searched from point `hint` (an index of P, or -1): a hint near the answer
  /// lets the search skip every cell farther from q than it. The refinement's vertices start at
  /// their input positions, so vertex i's own index is such a hint.
  Eigen::Index nearest(const Eigen::Vector3d& q, Eigen::Index hint) const;

  /// The points the grid was built on.
  const Eigen::MatrixX3d& points() const { return P_; }

 private:
  Eigen::MatrixX3d P_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double cell_ = 1;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<int> start_;      ///< cell c holds order_[start_[c] .. start_[c + 1])
  std::vector<int> order_;      ///< point indices sorted by cell
  std::vector<double> sorted_;  ///< the points' coordinates in order_'s order, x y z together

  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const;
};

}  // namespace atlas
