// L_b-lap, Atlas3D's bottom Laplacian-smoothness loss (docs/protocol.md §5.5), with its gradient with respect to
// every vertex.
#pragma once

#include <Eigen/Core>

#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// Which penalty of the uniform Laplacian delta_i the loss averages over the bottom vertices.
enum class BLapForm {
  abs_z,  ///< |delta_i,z|: the authors' code (bottom_laplacian_loss), the default
  norm,   ///< ||delta_i||_2: the paper's formula
};

/// The bottom band and the penalty of L_b-lap; the defaults are the authors' code's.
struct BLapSettings {
  BLapForm form = BLapForm::abs_z;
  double bottom_fraction = 0.02;  ///< bottom set: z < z_min + bottom_fraction (z_max - z_min)
};

/// L_b-lap = mean over the bottom vertices i of |delta_i,z| (or ||delta_i||), with the uniform
/// Laplacian delta_i = (mean of the neighbours of i along the mesh edges) - x_i.
///   V  #V by 3 vertex positions (z up, metres), F  #F by 3 triangles
/// Returns the value and dL/dV (#V by 3). The bottom set is selected at the given V and held
/// fixed for the gradient (as the authors' code does: its weights are not differentiated), so the
/// gradient is the derivative of the loss with the set frozen; it differs from the true
/// derivative only where moving a vertex would change the set. |.| and ||.|| at exactly 0 pass
/// no gradient. A vertex without neighbours has delta = 0. The loss is 0 when the set is empty
/// (a mesh with z_max = z_min).
LossValue L_b_lap(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const BLapSettings& settings = {});

}  // namespace atlas
