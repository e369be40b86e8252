// The paper's first post-processing baseline (appendix; docs/protocol.md): cut the mesh with a
// horizontal plane a little above its lowest point, so that it rests on the flat cap of the cut.
#pragma once

#include "methods/method.h"

namespace atlas {

/// What the cut-plane search tries.
struct CutPlaneConfig {
  std::string profile = "atlas3d";    ///< physics the result must stand under
  bool dt_fallback = true;  ///< its TRD runs take the stable-step fallback (PhysicsProfile::stable_step_fallback)
  /// Cut heights h in (0, this x height]. A cap whose static margin is positive can still tip under
  /// the authors' penalty contact: the springs first press evenly, so the load sits at the cap's
  /// centroid, not under the centre of mass, until the body has turned; a 0.2 x 0.2 x 0.8 m box
  /// leaning 16 degrees needs about a 2-degree margin, a cut at 17-18.5 % of its height (Warp 1.0.2
  /// agrees: TRD 0.557 at 15 %, 0.014 at 17 %). 0.2 leaves room for that; docs/methods.md.
  double max_height_fraction = 0.20;
  int steps = 40;  ///< ... tried at h_k = k / steps x that, k = 1..steps, smallest first (0.5 % apart)
  double trd_below = 0.02;            ///< the result stands: TRD over 2 s below this ...
  double support_tolerance =
      0.005;  ///< ... and the COM inside the support polygon (vertices within this x height of the lowest)
};

/// Cut-plane: the smallest h of the search whose cut stands (static margin > 0 on the cap, then
/// TRD below trd_below); the input unchanged, with the reason, when none does.
class CutPlaneMethod : public Method {
 public:
  /// "cut-plane".
  std::string name() const override { return "cut-plane"; }
  /// Every setting, defaults filled in.
  nlohmann::json resolved_config(const MethodConfig& config) const override;

 protected:
  /// The cut mesh: the vertices above the plane in their order with their UVs, then the new ones
  /// on the cut and the cap (so vertex count and order change); or `upright` when nothing works.
  Mesh refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const override;
};

/// The config in `config` (unknown keys and bad values name config.source and the key).
CutPlaneConfig cut_plane_config(const MethodConfig& config);

}  // namespace atlas
