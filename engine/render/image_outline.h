// Where in a view a mesh can appear: a polygon around its outline points as the camera projects
// them, the intersection of half-planes along 16 directions, each through the farthest point. The
// outline points are the corners of the cells of a coarse grid that hold a vertex, so the mesh
// lies in their convex hull: a ray through an image point outside the polygon cannot meet it,
// and the renderer gives it no traversal.
#pragma once

#include <array>
#include <utility>

#include <Eigen/Core>

#include "engine/render/orbit_cameras.h"

namespace atlas {

/// The corners of the cells, of a grid with `cells` cells along the longest side of V's bounding
/// box, that hold a row of V: a few thousand points whose convex hull holds every row of V.
Eigen::MatrixX3d outline_points(const Eigen::MatrixX3d& V, int cells = 32);

/// The projected outline of a point set.
class ImageOutline {
 public:
  /// The outline of the rows of `V` as `camera` projects them, a hundredth of a pixel wider (far
  /// more than the float traversal's rounding). The whole image plane when a point is not in
  /// front of the camera.
  ImageOutline(const Camera& camera, const Eigen::MatrixX3d& V);

  /// The x range [lo, hi] (pixel coordinates) where image row y meets the outline; lo > hi when
  /// it does not.
  std::pair<double, double> span(double y) const;

  /// Whether the rectangle [x0, x1] x [y0, y1] lies wholly outside the outline.
  bool misses(double x0, double y0, double x1, double y1) const;

  static constexpr int kDirections = 16;

 private:
  bool everywhere_ = false;
  std::array<double, kDirections> reach_{};  // the largest u_k . (x, y) of a projected point
};

}  // namespace atlas
