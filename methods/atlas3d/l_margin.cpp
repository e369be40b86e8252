#include "methods/atlas3d/l_margin.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "engine/mesh/mass_properties.h"
#include "methods/atlas3d/mass_properties_vjp.h"
#include "metrics/static_stability.h"

namespace atlas {

LossValue L_margin(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const MarginSettings& settings,
                   const Eigen::Vector3d& about) {
  if (!(settings.target_rad >= 0 && settings.target_rad < M_PI / 2) || !(settings.band >= 0 && settings.band <= 1))
    throw std::invalid_argument("L_margin: target_rad must lie in [0, pi/2) and band in [0, 1]");
  const Eigen::Index n = V.rows();
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(n, 3);
  if (n == 0 || F.rows() == 0) return out;
  if (!V.allFinite()) throw std::invalid_argument("L_margin: a vertex coordinate is not finite");

  const Eigen::Vector3d c = signed_volume_centroid(V, F, about);
  const double zmin = V.col(2).minCoeff();
  const double height = V.col(2).maxCoeff() - zmin;
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  std::vector<Eigen::Index> lowest;
  for (Eigen::Index i = 0; i < n; ++i)
    if (V(i, 2) <= zmin + 1e-12 * extent) lowest.push_back(i);
  // The polygon's corners as vertex indices, counter-clockwise (the static metric's polygon).
  std::vector<Eigen::Index> corner = support_corners(V, settings.band * height);
  if (corner.empty()) corner.push_back(lowest.front());

  const double tan_t = std::tan(settings.target_rad);
  const double h = c.z() - zmin;
  const Eigen::Vector2d p = c.head<2>();
  Eigen::Vector3d grad_c = Eigen::Vector3d::Zero();
  double grad_h = 0;  // dL/dh, carried to c_z and the lowest vertices below
  auto xy = [&](Eigen::Index i) -> Eigen::Vector2d { return V.row(i).head<2>().transpose(); };

  if (corner.size() == 1) {
    const Eigen::Vector2d w = p - xy(corner[0]);
    const double r = w.norm();
    out.value = h * tan_t + r;
    grad_h = tan_t;
    if (r > 0) {
      grad_c.head<2>() += w / r;
      if (settings.move_corners) out.gradient.row(corner[0]).head<2>() -= (w / r).transpose();
    }
  } else {
    // Edges a -> b with the inner side on the left; two corners give the segment both ways.
    std::vector<std::pair<Eigen::Index, Eigen::Index>> edges;
    const size_t k = corner.size();
    for (size_t e = 0; e < (k == 2 ? 1 : k); ++e) edges.emplace_back(corner[e], corner[(e + 1) % k]);
    if (k == 2) edges.emplace_back(corner[1], corner[0]);
    for (const auto& [ia, ib] : edges) {
      const Eigen::Vector2d a = xy(ia), t = xy(ib) - a;
      const double L = t.norm();
      if (!(L > 0)) continue;
      const Eigen::Vector2d u = t / L, inward(-u.y(), u.x());
      const Eigen::Vector2d w = p - a;
      const double d = inward.dot(w);
      const double gap = h * tan_t - d;
      if (!(gap > 0)) continue;
      out.value += gap;
      grad_h += tan_t;
      // d(d)/dp = inward; d(d)/db = -(s/L) inward; d(d)/da = -(1 - s/L) inward, s = u . w.
      const double s = u.dot(w) / L;
      grad_c.head<2>() -= inward;
      if (settings.move_corners) {
        out.gradient.row(ib).head<2>() += (s * inward).transpose();
        out.gradient.row(ia).head<2>() += ((1 - s) * inward).transpose();
      }
    }
  }
  if (out.value == 0) return out;
  grad_c.z() += grad_h;
  for (Eigen::Index i : lowest) out.gradient(i, 2) -= grad_h / double(lowest.size());
  signed_volume_centroid_vjp(V, F, grad_c, out.gradient, about);
  return out;
}

}  // namespace atlas
