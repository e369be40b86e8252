#include "methods/atlas3d/l_b_lap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet.h>

namespace atlas {
namespace {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

/// One bottom vertex's penalty of its Laplacian delta: |delta_z| or ||delta||, 0 with no
/// derivative at delta = 0 (resp. delta_z = 0). delta is linear in V, so the element's local
/// variables are delta's three components and the chain to the stencil is done by hand.
template <typename T>
T bottom_penalty(const Vec3<T>& delta, BLapForm form) {
  if (form == BLapForm::abs_z) {
    if (delta.z() == T(0.0)) return T(0.0);
    return delta.z() < T(0.0) ? T(-delta.z()) : delta.z();
  }
  const T sq = delta.squaredNorm();
  if (sq == T(0.0)) return T(0.0);
  using std::sqrt;
  return sqrt(sq);
}

}  // namespace

LossValue L_b_lap(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const BLapSettings& settings) {
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw std::invalid_argument("L_b_lap: F indexes a vertex outside V (" + std::to_string(V.rows()) + " rows)");
  const Eigen::Index n = V.rows();
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(n, 3);
  if (n == 0) return out;

  // The bottom set, chosen at this V and frozen for the gradient.
  const double z_min = V.col(2).minCoeff(), z_max = V.col(2).maxCoeff();
  const double threshold = z_min + settings.bottom_fraction * (z_max - z_min);
  std::vector<char> bottom(static_cast<size_t>(n), 0);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (V(i, 2) < threshold) bottom[static_cast<size_t>(i)] = 1, ++count;
  if (count == 0) return out;

  // Neighbours along the mesh edges, for the bottom vertices only (each neighbour once).
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(n));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k), v = F(f, (k + 1) % 3);
      if (u == v) continue;
      if (bottom[static_cast<size_t>(u)]) neighbours[static_cast<size_t>(u)].push_back(v);
      if (bottom[static_cast<size_t>(v)]) neighbours[static_cast<size_t>(v)].push_back(u);
    }

  const double weight = 1.0 / double(count);
  using Jet = ceres::Jet<double, 3>;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::vector<int>& nb = neighbours[static_cast<size_t>(i)];
    if (!bottom[static_cast<size_t>(i)] || nb.empty()) continue;  // no neighbours: delta = 0
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : nb) mean += V.row(j).transpose();
    const Eigen::Vector3d delta = mean / double(nb.size()) - V.row(i).transpose();
    Vec3<Jet> d;
    for (int k = 0; k < 3; ++k) d[k] = Jet(delta[k], k);
    const Jet penalty = bottom_penalty<Jet>(d, settings.form);
    out.value += weight * penalty.a;
    // d delta_i / d x_j = I / deg for each neighbour j, -I for x_i.
    const Eigen::RowVector3d g = weight * penalty.v.transpose();
    out.gradient.row(i) -= g;
    for (int j : nb) out.gradient.row(j) += g / double(nb.size());
  }
  return out;
}

}  // namespace atlas
