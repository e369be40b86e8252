// DSO's stability check (RuiningLi/dso evaluate_stability.py, docs/protocol.md §3.4) run with our simulator.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"

namespace atlas {

/// Which simulator runs the protocol.
enum class DsoEngine {
  kMujoco,  ///< MuJoCo itself, as DSO runs it (metrics/mujoco_dso)
  kNative,  ///< our penalty-contact simulator, an approximation of MuJoCo's soft contacts
};

/// Parses "mujoco" or "native"; throws std::invalid_argument naming both.
DsoEngine parse_dso_engine(const std::string& text);

/// The protocol's fixed settings: 10 s at 1 ms, unstable above 20 degrees.
struct DsoSettings {
  double T = 10.0;
  double dt = 1e-3;
  double threshold_deg = 20.0;
  DsoEngine engine = DsoEngine::kMujoco;
};

/// DSO's score and our folded companion to it.
struct DsoResult {
  double angle_deg = 0;   ///< 2 acos(w) of the final quaternion: total rotation, yaw included
  double tilt_deg = 0;    ///< angle the up axis turned: what the protocol means to measure
  bool unstable = false;  ///< angle_deg > threshold, as DSO decides
  double dt = 0;          ///< the step the run used, s
  bool stable_step_fallback = false;  ///< the settings' step was flagged integration_unstable; `dt` is the stable one
};

/// Normalises a copy of `mesh` (z up) as DSO does (centred on the vertex mean, scaled so the
/// largest absolute coordinate is 0.5, lowest vertex at z = 0), collides it through its convex
/// hull on the ground plane and reports the final rotation (our simulator: the native engine),
/// falling back to the stable step as PlacedBody::record does under `profile`.
DsoResult dso_protocol(const Mesh& mesh, const PhysicsProfile& profile, const DsoSettings& settings);

}  // namespace atlas
