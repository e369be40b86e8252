// The check a refinement attempt must pass before the restarts stop: the result stands for 2 s
// as placed (TRD) and under small tilts (perturbation success), with its own tilts, not the
// evaluation's.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"

namespace atlas {

/// What counts as standing, and how it is measured.
struct StandCheckSettings {
  double trd_below = 0.02;         ///< TRD over 2 s on the ground must be below this ...
  double phi_max = 0.02;           ///< ... and perturbation success at this phi_max, rad, ...
  int trials = 20;                 ///< ... over this many trials ...
  double success_at_least = 0.95;  ///< ... at least this
  /// ... and (the method's part of the check) the symmetric surface Chamfer distance to the input,
  /// measured as the benchmark's refinement cost measures it, at most this fraction of the
  /// diagonal (0: not checked).
  double chamfer_at_most = 0.01;
  std::string tilt_key = "atlas3d-restart-check";  ///< keys the trial tilts (evaluate keys them by mesh id)
};

/// The check's measurements of one mesh.
struct StandCheck {
  double trd = 0;
  double success = 0;
  double chamfer = 0;  ///< fraction of the diagonal, when chamfer_at_most > 0
  bool passed = false;
};

/// Measures `upright` (z up; it is put back with its lowest vertex on the ground) under `profile`.
StandCheck check_standing(const Mesh& upright, const PhysicsProfile& profile, const StandCheckSettings& settings);

}  // namespace atlas
