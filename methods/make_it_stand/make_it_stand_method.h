// The paper's second post-processing baseline: Make-It-Stand's inner carving (Prevost et al.
// 2013) without its deformation step. The interior is voxelised, a shell kept, and the voxels
// farthest on the centre of mass's side emptied until it projects inside the support polygon by
// a toppling angle theta, raised until the carved body stands in simulation too.
#pragma once

#include "methods/method.h"

namespace atlas {

/// The carving's settings.
struct MakeItStandConfig {
  std::string profile = "exact";     ///< the physics the carved body is weighed under (a cavity needs exact)
  int resolution = 64;               ///< voxels along the longest side
  double shell_fraction = 0.02;      ///< the shell kept, as a fraction of the bounding-box diagonal
  double theta = 0.02;               ///< carve until the toppling angle reaches this, rad: the COM inside the
                                     ///< support polygon shrunk by (COM height) tan(theta) ...
  double theta_step = 0.01;          ///< ... then simulate; while the carved body still tips (TRD run,
                                     ///< engine/sim/standing.h), carve on to theta + k theta_step ...
  double theta_max = 0.2;            ///< ... up to this, rad; past it the shape is not fixable
  double support_tolerance = 0.005;  ///< support polygon: vertices within this x height of the lowest
};

/// Make-It-Stand's carving: the outer surface unchanged (its vertices, faces and UVs come first,
/// as given), the cavity appended as an inner shell of voxel faces wound towards the cavity.
class MakeItStandMethod : public Method {
 public:
  /// "make-it-stand".
  std::string name() const override { return "make-it-stand"; }
  /// Every setting, defaults filled in.
  nlohmann::json resolved_config(const MethodConfig& config) const override;
  /// "exact": under atlas3d, Warp's unsigned tetrahedra count a cavity as extra volume.
  std::string judged_under() const override { return "exact"; }

 protected:
  /// The carved mesh, or `upright` with the reason when it already stands or carving cannot help.
  Mesh refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const override;
};

/// The config in `config` (unknown keys and bad values name config.source and the key).
MakeItStandConfig make_it_stand_config(const MethodConfig& config);

}  // namespace atlas
