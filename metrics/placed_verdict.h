// Whether a mesh stands as placed, decided as the benchmark decides it (engine/sim/standing.h):
// placed upright, statically standable, and then its TRD run. The refinements that change a mesh
// by a rule (cut-plane, make-it-stand, atlas3d's flattened base) call it on each candidate, so a
// method says "stands" only when the simulator agrees.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"

namespace atlas {

/// One mesh's verdict.
struct PlacedVerdict {
  double margin_rad = 0;  ///< static margin (toppling angle) of the support band's polygon, rad
  double trd = -1;        ///< TRD of the 2 s run on the ground; -1: not simulated (margin <= 0) or no verdict
  double dt = 0;          ///< the step the run used, s (0: not simulated)
  bool stable_step_fallback = false;  ///< the profile's step was flagged and the run took the stable one
  bool stands = false;    ///< stands_as_placed(trd, margin_rad > 0)
  std::string error;      ///< why the run has no verdict (integration_unstable, diverged), else empty
};

/// `mesh` placed upright under `profile` (its centre of mass over the origin, lowest vertex on
/// z = 0), its static margin in the band `support_fraction` of its height, and, when that is
/// positive, its TRD run at default_step(profile) with the profile's stable-step fallback.
PlacedVerdict placed_verdict(Mesh mesh, const PhysicsProfile& profile, double support_fraction);

}  // namespace atlas
