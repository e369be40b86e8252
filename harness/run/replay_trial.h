// The `replay` work item: one perturbation trial of one mesh, every sample kept, and its verdict.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "metrics/perturbation_success.h"

namespace atlas {

/// A trial as the command states it.
struct ReplayRequest {
  double phi_x = 0, phi_y = 0;  ///< rad: the body is turned by R_y(phi_y) R_x(phi_x) before it drops
  double T = 2.0;               ///< simulated time, s
  std::string profile = "atlas3d";
  std::string platform = "plane";
  std::string success_rule = "upright-end";
};

/// The checked values of a request.
struct ReplaySettings {
  double phi_x = 0, phi_y = 0;
  PhysicsProfile profile;
  Platform platform;
  PerturbationSettings trial;  ///< every sample recorded, no early exit
};

/// The settings of `request`. Throws std::invalid_argument naming --T, --profile, --platform or
/// --success-rule for a bad value, so that every value is checked before a mesh is read.
ReplaySettings replay_settings(const ReplayRequest& request);

/// A replayed trial: its samples and verdict, and what it ran on.
struct Replay {
  TrialResult trial;
  std::string platform;  ///< the platform's name
  std::string rule;      ///< the success rule's name
  std::string contacts;  ///< the contact set the run used ("all (hull band exceeded)" after a fallback)
};

/// Runs the trial of `settings` for `upright` (as load_upright leaves it).
Replay replay_trial(const Mesh& upright, const ReplaySettings& settings);

/// The replay as JSON: phi_x, phi_y, t, top_m and tilt_deg (one per sample), initial_top_m,
/// reference_top_m, worst_deviation, final_tilt_deg, success, platform, success_rule, contacts.
nlohmann::json to_json(const Replay& replay, const ReplaySettings& settings);

}  // namespace atlas
