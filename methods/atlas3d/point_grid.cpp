#include "methods/atlas3d/point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace atlas {

PointGrid::PointGrid(const Eigen::MatrixX3d& P, double per_cell) : P_(P) {
  if (P.rows() == 0) throw std::invalid_argument("PointGrid: no points");
  lo_ = P.colwise().minCoeff().transpose();
  const Eigen::Vector3d extent = P.colwise().maxCoeff().transpose() - lo_;
  // Points of a surface fill a 2-D sheet: size cells by area, so a cell holds about per_cell points
  // of a sheet spanning the box's two largest sides.
  Eigen::Vector3d e = extent;
  std::sort(e.data(), e.data() + 3);
  const double area = std::max(e[1] * e[2], 1e-300);
  cell_ = std::sqrt(area * per_cell / double(P.rows()));
  // ... but never more cells than points: an empty cell still costs memory and a visit.
  const double volume = std::max(extent[0], 1e-12) * std::max(extent[1], 1e-12) * std::max(extent[2], 1e-12);
  cell_ = std::max(cell_, std::cbrt(volume / double(P.rows())));
  if (!(cell_ > 0)) cell_ = std::max(extent.maxCoeff(), 1.0);
  for (int k = 0; k < 3; ++k) dims_[k] = std::clamp(static_cast<int>(std::floor(extent[k] / cell_)) + 1, 1, 1024);
  const size_t cells = size_t(dims_[0]) * dims_[1] * dims_[2];
  std::vector<int> cell_index(P.rows());
  start_.assign(cells + 1, 0);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::Vector3i c = cell_of(P.row(i).transpose());
    cell_index[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
    ++start_[cell_index[i] + 1];
  }
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  order_.resize(P.rows());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (Eigen::Index i = 0; i < P.rows(); ++i) order_[fill[cell_index[i]]++] = static_cast<int>(i);
  sorted_.resize(3 * order_.size());
  for (size_t k = 0; k < order_.size(); ++k)
    for (int d = 0; d < 3; ++d) sorted_[3 * k + d] = P(order_[k], d);
}

Eigen::Vector3i PointGrid::cell_of(const Eigen::Vector3d& p) const {
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k) c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo_[k]) / cell_)), 0, dims_[k] - 1);
  return c;
}

Eigen::Index PointGrid::nearest(const Eigen::Vector3d& q, Eigen::Index hint) const {
  const Eigen::Vector3i c = cell_of(q);
  double best = std::numeric_limits<double>::infinity();
  Eigen::Index best_i = -1;
  if (hint >= 0 && hint < P_.rows()) {
    best = (P_.row(hint).transpose() - q).squaredNorm();
    best_i = hint;
  }
  // Squared distance from q to cell index k's slab along axis a, widened by a rounding margin (a
  // point's cell comes from a rounded division); the last slab is open above (points past the
  // 1024-cell cap are clamped into it), the first holds nothing below lo_.
  const double slack = 1e-9 * cell_ + 1e-12 * lo_.cwiseAbs().maxCoeff();
  auto gap = [&](int a, int k) {
    const double low = lo_[a] + k * cell_ - slack;
    const double high = k + 1 == dims_[a] ? std::numeric_limits<double>::infinity() : low + cell_ + 2 * slack;
    const double d = q[a] < low ? low - q[a] : q[a] > high ? q[a] - high : 0.0;
    return d * d;
  };
  const int max_r = dims_.maxCoeff();
  for (int r = 0; r <= max_r; ++r) {
    // Every cell at Chebyshev index distance r from c (the shell), clipped to the grid; a cell
    // farther from q than the best point so far cannot hold a nearer one (an equal one still counts).
    auto visit = [&](int x, int y, int z) {
      if (gap(0, x) + gap(1, y) + gap(2, z) > best) return;
      const size_t cell = (size_t(z) * dims_[1] + y) * dims_[0] + x;
      for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
        const int i = order_[k];
        const double* p = &sorted_[3 * size_t(k)];
        const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
        const double d = dx * dx + dy * dy + dz * dz;
        if (d < best || (d == best && i < best_i)) {
          best = d;
          best_i = i;
        }
      }
    };
    for (int z = std::max(c[2] - r, 0); z <= std::min(c[2] + r, dims_[2] - 1); ++z)
      for (int y = std::max(c[1] - r, 0); y <= std::min(c[1] + r, dims_[1] - 1); ++y) {
        if (std::abs(z - c[2]) == r || std::abs(y - c[1]) == r) {
          for (int x = std::max(c[0] - r, 0); x <= std::min(c[0] + r, dims_[0] - 1); ++x) visit(x, y, z);
        } else {
          if (c[0] - r >= 0) visit(c[0] - r, y, z);
          if (r > 0 && c[0] + r < dims_[0]) visit(c[0] + r, y, z);
        }
      }
    // Cells beyond shell r lie at least r cell widths from q's projection onto the grid's box, and
    // projecting onto a convex box never lengthens a distance to a point inside it.
    if (best_i >= 0 && std::sqrt(best) <= r * cell_) break;
    // After q's own cell: a point filed in any other cell lies beyond one of this cell's inner
    // walls, widened by the slack. When the best so far is nearer than every such wall (by a
    // margin over rounding), no other point can be as near, and the answer is already final.
    if (r == 0 && best_i >= 0) {
      double wall = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a) {
        const double low = lo_[a] + c[a] * cell_;
        if (c[a] > 0) wall = std::min(wall, q[a] - low);
        if (c[a] + 1 < dims_[a]) wall = std::min(wall, low + cell_ - q[a]);
      }
      wall -= 2 * slack;
      if (wall > 0 && best < wall * wall * (1 - 1e-9)) break;
    }
  }
  return best_i;
}

}  // namespace atlas
