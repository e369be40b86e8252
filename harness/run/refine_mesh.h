// The `refine` work item: one upright mesh through one method, with the log the command writes.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"
#include "methods/method.h"
#include "methods/refine_log.h"

namespace atlas {

/// A refined mesh and the JSON log of how it came about.
struct RefinedMesh {
  Mesh mesh;           ///< in the input's upright frame, vertex order kept (docs/methods.md)
  nlohmann::json log;  ///< the method's log (to_json(RefineLog)), its resolved config, provenance,
                       ///< profile, frame, vertices, faces, metrics {before, after, cost} and total_seconds
};

/// Refines `upright` (as load_upright leaves it) with method `method` under `config`, judging the
/// before and after under `profile`. `on_iteration` (may be empty) sees every iteration as it
/// ends. Throws std::invalid_argument naming config.source and the key for a bad config, before
/// any work, and what the method throws.
RefinedMesh refine_mesh(const Mesh& upright, const std::string& method, const MethodConfig& config,
                        const PhysicsProfile& profile, const std::function<void(const IterationRecord&)>& on_iteration);

}  // namespace atlas
