// L_stand, Atlas3D's standing loss (docs/protocol.md §5.2): how far the body has turned after T seconds of the
// simulation, with its gradient with respect to every vertex by reverse-mode accumulation over
// the stored trajectory.
#pragma once

#include <optional>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// The simulation behind L_stand. Training T runs 0.5 to 2 s (the authors' adaptive rule lives in
/// the refinement loop); dt and the profile are the evaluation's.
struct StandSettings {
  double T = 2.0;    ///< simulated time, s (a whole number of dt)
  double dt = 1e-3;  ///< s
  PhysicsProfile profile = physics_profile("atlas3d");
  Platform platform = ground_plane();
  /// When set, the body's mass and inertia are taken from here instead of from the mesh (the centre
  /// of mass is always the mesh's). The refinement in profile atlas3d treats mass and inertia as
  /// constants, as the authors' run did; holding them makes the value consistent with that gradient.
  std::optional<MassProperties> held_mass_inertia;
};

/// L_stand = ||R(T) - R(0)||_F^2 for `placed` (the mesh on its platform in the body frame, lowest
/// point touching, as place_upright / place_on_platform leave it) released at rest, and dL/dV.
/// The gradient flows through every contact of every step and the centre of mass; in profile
/// "exact" also through mass and inertia (in "atlas3d" they are constants, as in the authors' run).
/// The contact set of each step is the one the forward run found (switching is not differentiated).
/// The mesh is not re-placed inside: moving the lowest vertex moves where the body starts.
/// Every vertex is a contact candidate (the touching set is the hull-band set's, so the run is
/// the evaluation's). `layout` (optional) is the candidates' clustering a training loop keeps from
/// call to call on its iterates of one mesh: it is refit, not rebuilt (build_sim_model), which
/// leaves only the mass properties and the runs themselves to pay per call. The value and gradient
/// do not depend on it.
LossValue L_stand(const Mesh& placed, const StandSettings& settings = {}, CandidateLayout* layout = nullptr);

/// L_stand's value alone, from the same run unrecorded: what a forward evaluation of the loss
/// costs (the value equals L_stand(...).value).
double L_stand_value(const Mesh& placed, const StandSettings& settings = {}, CandidateLayout* layout = nullptr);

}  // namespace atlas
