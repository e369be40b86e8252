// Static stability without simulation (Make-It-Stand's view, docs/protocol.md §3.3): support polygon, whether the
// centre of mass projects inside it, and the smallest toppling angle.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace atlas {

/// The support polygon and the stability margin of a body resting on z = min z.
struct StaticStability {
  bool standable = false;
  /// Smallest toppling angle atan(distance to edge / COM height) over the support edges, rad;
  /// negative (minus the angle to the nearest point of the polygon) when the COM projects outside.
  double margin_rad = 0;
  double com_height = 0;                         ///< above the lowest vertex, m
  std::vector<Eigen::Vector2d> support_polygon;  ///< counter-clockwise, x y
};

/// The support polygon's corners: the indices of the vertices of `V` (#V by 3, z up) within
/// `tolerance` metres of the lowest one that lie on their 2-D hull, counter-clockwise.
std::vector<Eigen::Index> support_corners(const Eigen::MatrixX3d& V, double tolerance);

/// Support polygon = 2-D hull of the vertices of `V` (#V by 3, z up) within `tolerance` metres of
/// the lowest one; `com` is the centre of mass in the same frame.
StaticStability static_stability(const Eigen::MatrixX3d& V, const Eigen::Vector3d& com, double tolerance);

/// static_stability with the support band `fraction` of the body's height (max z - min z of V);
/// the static metric's default, which evaluate reports, is 0.005.
StaticStability static_stability_in_band(const Eigen::MatrixX3d& V, const Eigen::Vector3d& com, double fraction);

}  // namespace atlas
