// Assembling an item's record: the body's mass properties and validation, then each metric's part.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "metrics/metric.h"

namespace atlas {

/// The physics every metric of a run is judged under.
struct Physics {
  PhysicsProfile profile = physics_profile("atlas3d");
  ContactSet contacts = ContactSet::kAuto;
  Platform platform = ground_plane();
};

/// The metrics of a run, in record order.
using MetricList = std::vector<std::unique_ptr<Metric>>;

/// Sets every key the body part and `metrics` would fill to null in `record` (an item that
/// fails keeps the record's shape).
void null_record_keys(const MetricList& metrics, nlohmann::json& record);

/// Fills `record` for the upright mesh `upright` (lowest vertex on z = 0, centre of mass over the
/// origin): validation, mass, volume, centre of mass and inertia under the profile, then each
/// metric's part in order; each metric's wall time is added to (*seconds)[name] when `seconds` is
/// set. `files_root` is the results store a metric may write files into and `prompt` the row's
/// text prompt (MetricInput). A metric whose run is flagged integration_unstable gets null keys, and the record its
/// `error` and `error_kind: "integration_unstable"`; the other metrics still fill theirs. Throws
/// what a metric throws otherwise.
void fill_record(const std::string& id, const Mesh& upright, const Physics& physics, const MetricList& metrics,
                 nlohmann::json& record, std::map<std::string, double>* seconds = nullptr,
                 const std::string& files_root = "", const std::string& prompt = "");

/// The physics as JSON: profile constants, contact set and platform (for result headers).
nlohmann::json to_json(const Physics& physics);

}  // namespace atlas
