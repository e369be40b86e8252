// Atlas3D's refinement loop in post-processing mode (paper §4 and Fig. 7e; docs/protocol.md §5): Adam on the
// vertex positions of a finished mesh against the physical losses, a fidelity term standing in
// for SDS, and an optional external guidance.
#pragma once

#include "engine/mesh/mesh.h"
#include "methods/atlas3d/guidance.h"
#include "methods/atlas3d/refine_config.h"
#include "methods/refine_log.h"

namespace atlas {

/// Refines `upright` (z up, lowest vertex on z = 0) by minimising
///   w_stable L_stable + w_normal L_normal + w_b_lap L_b_lap + w_laplacian L_laplacian
///   + w_chamfer L_chamfer + w_guidance guidance [+ w_stand L_stand on every stand_every-th iteration]
/// with Adam (lr = lr_fraction x the input's bounding-box diagonal, decaying geometrically to lr_decay
/// times that by the last iteration; with smoothing > 0 the steps are taken on (I + smoothing K) V,
/// K the edge-graph Laplacian). L_stand is simulated on a copy translated so its lowest vertex is on
/// z = 0, and its gradient (translation-free) is applied on those iterations only, as the authors do
/// (or, with stand_reuse_gradient, the default, the last one on every iteration); its T starts at
/// T_min and grows by T_step after each
/// L_stand below T_adapt_below until T_max. Stops when, on stop_checks consecutive L_stand
/// iterations at T_max, L_stand < stop_stand_below and L_stable = 0, or after `iterations` steps,
/// or when the surface Chamfer distance to the input (measured every chamfer_budget_every
/// iterations) exceeds chamfer_budget x diagonal (then the last measured iterate within it is
/// returned); a loop that ends without standing returns the input if the result's L_stand(T_max)
/// is above the input's. With skip_if_standing an input that stands as placed (stands_as_placed:
/// statically standable, TRD below 0.02) is returned unchanged.
/// L_chamfer's nearest-vertex pairs are searched every chamfer_pairs_every iterations and held
/// fixed in between. The result keeps upright's vertex order, faces, UVs and source. `log` may be null.
Mesh refine_atlas3d(const Mesh& upright, const RefineConfig& config, Guidance& guidance, RefineLog* log);

}  // namespace atlas
