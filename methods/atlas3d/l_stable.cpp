#include "methods/atlas3d/l_stable.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/mesh/mass_properties.h"
#include "methods/atlas3d/mass_properties_vjp.h"

namespace atlas {
namespace {

/// The indices whose value lies within `tol` of the smallest value of `p` (at least one).
std::vector<Eigen::Index> argmin_ties(const Eigen::VectorXd& p, double tol) {
  const double lowest = p.minCoeff();
  std::vector<Eigen::Index> ties;
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (p[i] <= lowest + tol) ties.push_back(i);
  return ties;
}

void check_inputs(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const StableSettings& s) {
  if (s.azimuths < 1 || s.tilts < 1)
    throw std::invalid_argument("L_stable: azimuths and tilts must be positive (got " + std::to_string(s.azimuths) +
                                ", " + std::to_string(s.tilts) + ")");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw std::invalid_argument("L_stable: F indexes a vertex outside V (" + std::to_string(V.rows()) + " rows)");
}

}  // namespace

LossValue L_stable(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const StableSettings& settings,
                   const Eigen::Vector3d& about) {
  check_inputs(V, F, settings);
  const Eigen::Index n = V.rows();
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(n, 3);
  if (n == 0) return out;

  // Centre of mass (its gradient is signed_volume_centroid_vjp's below).
  const Eigen::Vector3d c = signed_volume_centroid(V, F, about);

  // Ties: heights within a rounding-sized fraction of the mesh extent count as the same minimum.
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const double tol = 1e-12 * extent;

  // h0 = c_z - min_i z_i; its gradient: +e_z on c, -e_z shared over the lowest vertices.
  const Eigen::VectorXd z = V.col(2);
  const std::vector<Eigen::Index> low0 = argmin_ties(z, tol);
  const double h0 = c.z() - z.minCoeff();

  // Only vertices near the bottom can be lowest under a tilt of at most max_tilt: against the
  // lowest vertex m, vertex i sits at least cos(t) (z_i - z_m) - sin(t) |xy_i - xy_m| higher, so
  // one with z_i - z_m > tan(max_tilt) |xy_i - xy_m| + 2 tol / cos(max_tilt) is never within tol
  // of a minimum. The heights below are taken over the rest only (the same minima and ties).
  // (Tilts near a right angle or beyond keep every vertex.) The kept set must be exactly this
  // test's (a row's bits in B * d below depend on its place in B), so the vertices clearly below
  // the rise or far too high (squared, without a root, by far more than rounding) are decided
  // first, and the test is evaluated as written for the rest.
  const Eigen::Index m = low0.front();
  const double t = std::abs(settings.max_tilt);
  const bool filter = t < 1.4;
  const double slope = filter ? std::tan(t) : 0.0, rise = filter ? 2 * tol / std::cos(t) : 0.0;
  const double slope2 = slope * slope, clear = 1e-9 * extent;
  std::vector<Eigen::Index> bottom;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!filter) {
      bottom.push_back(i);
      continue;
    }
    const double above = z[i] - z[m], up = above - rise;
    if (up < -clear) {  // below the rise: kept whatever the distance across
      bottom.push_back(i);
      continue;
    }
    const double dx = V(i, 0) - V(m, 0), dy = V(i, 1) - V(m, 1);
    const double reach2 = slope2 * (dx * dx + dy * dy);
    if (up > clear && up * up > reach2 * (1 + 1e-4)) continue;  // far too high (most vertices)
    if (above <= slope * std::hypot(dx, dy) * (1 + 1e-12) + rise) bottom.push_back(i);
  }
  Eigen::MatrixX3d B(static_cast<Eigen::Index>(bottom.size()), 3);
  for (size_t r = 0; r < bottom.size(); ++r) B.row(static_cast<Eigen::Index>(r)) = V.row(bottom[r]);

  const int J = settings.azimuths, K = settings.tilts;
  const double weight = 1.0 / (double(J) * double(K));
  Eigen::Vector3d grad_c = Eigen::Vector3d::Zero();
  int active = 0;  // hinge terms with h0 - h_jk > 0
  for (int j = 0; j < J; ++j) {
    const double phi = 2.0 * M_PI * j / J;
    for (int k = 1; k <= K; ++k) {
      const double theta = settings.max_tilt * k / K;
      // z after Y @ R_z(phi) @ R_y(theta) is Y . d, d = R_z(phi) R_y(theta) e_z.
      const Eigen::Vector3d d(std::cos(phi) * std::sin(theta), std::sin(phi) * std::sin(theta), std::cos(theta));
      const Eigen::VectorXd p = B * d;
      const double h = d.dot(c) - p.minCoeff();
      const double gap = h0 - h;
      if (!(gap > 0)) continue;  // hinge inactive, or exactly at its kink: no gradient
      out.value += weight * gap;
      ++active;
      // d(gap) = (e_z - d) . dc - dz_low0 + d . dx_low
      grad_c += weight * (Eigen::Vector3d::UnitZ() - d);
      const std::vector<Eigen::Index> low = argmin_ties(p, tol);
      for (Eigen::Index i : low)
        out.gradient.row(bottom[static_cast<size_t>(i)]) += (weight / double(low.size())) * d.transpose();
    }
  }
  if (active == 0) return out;
  for (Eigen::Index i : low0) out.gradient(i, 2) -= active * weight / double(low0.size());

  // Through the centre of mass.
  signed_volume_centroid_vjp(V, F, grad_c, out.gradient, about);
  return out;
}

}  // namespace atlas
