// The `evaluate` work item: one mesh in, one result record out, errors recorded, never thrown.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "metrics/dso_protocol.h"
#include "metrics/perturbation_success.h"
#include "harness/run/mesh_item.h"
#include "harness/run/record.h"
#include "engine/sim/simulate.h"

namespace atlas {

/// Settings of an evaluation run; every field is written into the result file.
struct EvaluateOptions {
  PhysicsProfile profile = physics_profile("atlas3d");
  ContactSet contacts = ContactSet::kAuto;
  Platform platform = ground_plane(); ///< what the TRD run and the perturbation trials stand on
  SimSettings sim;                    ///< the TRD run: dt 1e-3 s, T 2 s, samples every 0.02 s
  double support_tolerance = 0.005;   ///< support polygon band, as a fraction of the mesh height
  bool dso = true;                    ///< also run the 10 s DSO protocol
  DsoSettings dso_settings;
  bool perturbation = false;          ///< also run the perturbation sweep (docs/protocol.md §3.2)
  PerturbationSettings perturbation_settings;
};

/// The metrics `evaluate` runs with `options`, in record order: static, trd, then perturbation
/// and dso when asked for.
MetricList evaluate_metrics(const EvaluateOptions& options);

/// The run parameters as JSON (profile constants, dt, T, rules), for the result file header.
nlohmann::json to_json(const EvaluateOptions& options);

/// Loads, orients, validates, places and simulates one mesh, returning its record (docs/protocol.md §3
/// metrics; keys listed in docs/commands.md). Any failure becomes a record whose "error" names the file.
nlohmann::json evaluate_mesh(const MeshItem& item, const EvaluateOptions& options);

}  // namespace atlas
