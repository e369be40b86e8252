// The seam where an external guidance gradient (score distillation, SDS) joins Atlas3D's loop.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"
#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// A loss supplied from outside the physics, e.g. an SDS gradient from a diffusion model rendered
/// at the current mesh. The loop adds weight_guidance * guidance(...) to its objective. The
/// default is the null guidance (post-processing mode, paper Fig. 7e): value 0, zero gradient.
class Guidance {
 public:
  virtual ~Guidance() = default;

  /// Name recorded in the refinement log.
  virtual std::string name() const { return "none"; }

  /// The loss at `current` (vertex order, faces and UVs of the input) and dL/dV (#V by 3) on
  /// iteration `iteration` (0-based); may keep state between calls (noise levels, views).
  virtual LossValue guidance(const Mesh& current, int iteration) {
    (void)iteration;
    LossValue out;
    out.gradient = Eigen::MatrixX3d::Zero(current.V.rows(), 3);
    return out;
  }
};

}  // namespace atlas
