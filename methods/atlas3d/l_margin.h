// L_margin (ours, issue 17): the static stability margin made a loss. The centre of mass must
// project inside the support polygon with room to tilt by a target angle before it tips over an
// edge; its gradient moves the centre of mass and the polygon's corners.
#pragma once

#include <Eigen/Core>

#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// The support polygon and the margin L_margin asks for.
struct MarginSettings {
  double target_rad = 0.1;  ///< toppling angle asked for over every support edge, rad
  double band = 0.005;      ///< support vertices: within this fraction of the height of the lowest (evaluate's band)
  /// true: the gradient also moves the polygon's corners outward (widening the base); false: they
  /// are held, and only the centre of mass (through every vertex) and the height are moved.
  bool move_corners = true;
};

/// L_margin = sum over the support polygon's edges e of max(h tan(target) - d_e, 0), in metres:
/// c the signed-volume centre of mass about `about` (as L_stable's), h = c_z - min z its height
/// above the lowest vertex, d_e the signed distance (positive inside) of c's ground projection
/// from edge e's line. The polygon is the counter-clockwise 2-D hull of the vertices within
/// band * height of the lowest (metrics/static_stability's). A hull of two corners counts its
/// segment in both directions; of one corner, the term is h tan(target) + |c - corner|. Zero
/// exactly when the static margin of every edge is at least the target.
///   V  #V by 3 (z up), F  #F by 3 outward
/// Returns the value and dL/dV: through c into every vertex, through the edge lines into the
/// polygon's corners (x, y) unless settings.move_corners is false, and through h into the lowest
/// vertices (shared equally on ties).
/// The choice of support vertices is held fixed (it is piecewise constant in V).
LossValue L_margin(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const MarginSettings& settings = {},
                   const Eigen::Vector3d& about = Eigen::Vector3d::Zero());

}  // namespace atlas
