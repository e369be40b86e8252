// L_stable, Atlas3D's potential-well (stable-equilibrium) loss (docs/protocol.md §5.3), with its gradient with
// respect to every vertex, the signed-volume centre of mass included.
#pragma once

#include <Eigen/Core>

#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// The tilt sampling of L_stable; the defaults are the paper's and the authors' code's.
struct StableSettings {
  int azimuths = 20;      ///< phi_j = 2 pi j / azimuths, j = 0..azimuths-1
  int tilts = 10;         ///< theta_k = max_tilt k / tilts, k = 1..tilts
  double max_tilt = 0.1;  ///< rad
};

/// L_stable = sum_jk max(h0 - h_jk, 0) / (azimuths * tilts): with c the signed-volume centre of
/// mass (signed_volume_centroid, about the mesh origin) and Y = X - c, h0 = -min_i Y_iz and
/// h_jk = -min_i of the z coordinate of Y rotated by R_z(phi_j) R_y(theta_k) in the authors'
/// row-vector convention (Y @ R_z @ R_y), i.e. -min_i Y_i . d_jk with the tilted up axis
/// d_jk = R_z(phi_j) R_y(theta_k) z = (cos phi sin theta, sin phi sin theta, cos theta). (Read as
/// column vectors, R Y, the azimuth would drop out: R_z leaves z alone.) Zero exactly when every
/// sampled tilt raises the centre of mass above the new lowest point.
///   V  #V by 3 vertex positions (z up, metres), F  #F by 3 triangles, outward winding
/// Returns the value and dL/dV (#V by 3), a subgradient where the loss has kinks:
///   - min ties: vertices whose height is within 1e-12 of the mesh extent of the minimum share
///     the gradient of that minimum equally (the average of the active pieces, a member of the
///     Clarke subdifferential, independent of vertex order);
///   - a hinge max(x, 0) at exactly x = 0 contributes nothing (flat wells get zero gradient).
/// The gradient flows through c into every vertex of every face. A mesh of zero signed volume
/// falls back to the vertex mean for c, as signed_volume_centroid does, with its gradient.
/// Vertices not referenced by F still take part in the minima (as in the authors' code).
/// `about` is the point the centroid is taken about (the mesh's centroid_origin).
LossValue L_stable(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const StableSettings& settings = {},
                   const Eigen::Vector3d& about = Eigen::Vector3d::Zero());

}  // namespace atlas
