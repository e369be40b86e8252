// Adam (Kingma & Ba 2015) on the vertex positions of a mesh: the optimiser of Atlas3D's loop.
#pragma once

#include <Eigen/Core>

namespace atlas {

/// Adam's constants. Atlas3D's (on its SDF grid): lr 0.01, betas (0.9, 0.99), eps 1e-15. In vertex
/// space the step size is a length: refine_config sets lr to a fraction of the bounding-box diagonal.
struct AdamSettings {
  double lr = 0.01;     ///< step size: with eps ~ 0 each coordinate moves at most about lr per step
  double beta1 = 0.9;   ///< first-moment decay
  double beta2 = 0.99;  ///< second-moment decay
  double eps = 1e-15;   ///< added to sqrt(v_hat)
  /// Also added to sqrt(v_hat): this fraction of the largest sqrt(v_hat) over all coordinates, so
  /// that coordinates whose gradient is far below the largest move in proportion to it rather
  /// than by a full step, whatever the loss's overall scale (0: plain Adam).
  double eps_relative = 0;
  /// One second moment for all coordinates, the largest (Nicolet et al. 2021's uniform Adam): each
  /// step is lr m_hat / sqrt(max v_hat), so the update keeps the gradient's shape. Smooth steps
  /// need it: per-coordinate scaling would undo their preconditioning.
  bool uniform = false;
};

/// Adam's state for a #V by 3 parameter block: first and second moments and the step count.
class Adam {
 public:
  /// Zero moments for `rows` by 3 parameters.
  Adam(Eigen::Index rows, const AdamSettings& settings);

  /// One bias-corrected Adam update of X (#V by 3) against its gradient G (#V by 3), in place.
  void step(Eigen::MatrixX3d& X, const Eigen::MatrixX3d& G);

  /// Changes the step size for the following updates (a schedule); the moments are kept.
  void set_lr(double lr) { s_.lr = lr; }

  /// Forgets the moments and the step count: the next update is a first step again.
  void restart();

  /// Updates taken so far.
  int steps() const { return t_; }

 private:
  AdamSettings s_;
  Eigen::MatrixX3d m_, v_;
  int t_ = 0;
};

}  // namespace atlas
