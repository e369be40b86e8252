// The `evaluate` work item: one mesh in, one result record out, errors recorded, never thrown.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/sim/simulate.h"
#include "harness/run/mesh_item.h"
#include "harness/run/record.h"
#include "metrics/dso_protocol.h"
#include "metrics/perturbation_success.h"

namespace atlas {

/// Settings of an evaluation run; every field is written into the result file.
struct EvaluateOptions {
  PhysicsProfile profile = physics_profile("atlas3d");
  ContactSet contacts = ContactSet::kAuto;
  Platform platform = ground_plane();  ///< what the TRD run and the perturbation trials stand on
  SimSettings sim;                     ///< the TRD run: dt 1e-3 s, T 2 s, samples every 0.02 s
  double support_tolerance = 0.005;    ///< support polygon band, as a fraction of the mesh height
  bool static_stability = true;        ///< run the static metric (the command always does)
  bool trd = true;                     ///< run the TRD metric (the command always does)
  bool dso = true;                     ///< also run the 10 s DSO protocol
  DsoSettings dso_settings;
  bool perturbation = false;  ///< also run the perturbation sweep (docs/protocol.md §3.2)
  PerturbationSettings perturbation_settings;
};

/// The metrics `evaluate` runs with `options`, in record order: static, trd, then perturbation
/// and dso, each when asked for.
MetricList evaluate_metrics(const EvaluateOptions& options);

/// The run parameters as JSON (profile constants, dt, T, rules), for the result file header.
nlohmann::json to_json(const EvaluateOptions& options);

/// Loads, orients, validates, places and simulates one mesh, returning its record (docs/protocol.md §3
/// metrics; keys listed in docs/commands.md). Any failure becomes a record whose "error" names the file.
nlohmann::json evaluate_mesh(const MeshItem& item, const EvaluateOptions& options);

/// The record of `mesh`, a mesh as a file gives it (item.path is only its name in the record),
/// oriented by item.up, scaled by item.extent and placed as evaluate_mesh does. A run without a
/// verdict (integration_unstable, scale_error) is a record with its error, as evaluate_mesh
/// writes it; anything else that fails (a mesh that cannot be placed, a bad value) is thrown.
nlohmann::json evaluate_loaded(const MeshItem& item, const Mesh& mesh, const EvaluateOptions& options);

/// Throws std::invalid_argument naming --dt or --T unless the run has a whole number of steps per
/// sample and of samples (dt 0, "auto", checks T only).
void check_run_shape(const SimSettings& settings);

/// An evaluation as the command states it: the names and numbers as given. Each one alone was
/// checked when it was parsed (a profile is a profile); evaluate_options checks how they combine.
struct EvaluateRequest {
  std::string profile = "atlas3d";
  std::string contacts = "auto";
  std::string platform = "plane";
  std::string dt;      ///< seconds, "auto", or "" for the profile's (exact: auto, else the authors' 1 ms)
  double T = 2.0;      ///< s
  bool dt_fallback = true;  ///< PhysicsProfile::stable_step_fallback
  double density = 0;  ///< kg/m^3; 0: the profile's
  double ke = -1, kd = -1, kf = -1, mu = -1;  ///< the contact law's; negative: the profile's
  double support_tolerance = 0.005;           ///< fraction of the height
  bool dso = true;
  std::string dso_engine = "mujoco";
  bool perturbation = false;
  int trials = 100;
  uint64_t seed = 0;
  std::vector<double> phi_max;  ///< rad; empty: the default sweep
  std::string success_rule = "upright-end";
};

/// The options `request` asks for. Throws std::invalid_argument naming the option (--contacts,
/// --dt, --T, --dso-engine) when the values do not go together: hull contacts on a sphere, a step
/// or a time that is no whole number of samples, MuJoCo asked for in a build without it.
EvaluateOptions evaluate_options(const EvaluateRequest& request);

/// An evaluation's result file: the header (provenance, parameters) and one record per mesh.
struct EvaluateRun {
  nlohmann::json doc;
  size_t failed = 0;  ///< records with an error
};

/// Called as each mesh finishes: how many are done of how many, the mesh, its record, its seconds.
using EvaluateProgress =
    std::function<void(size_t done, size_t total, const MeshItem& item, const nlohmann::json& record, double seconds)>;

/// Evaluates `items` under `options` on the process's task pool (records in the items' order);
/// `run_name` names the run in the file; `progress` (may be empty) is called under a lock.
EvaluateRun evaluate_meshes(const std::vector<MeshItem>& items, const EvaluateOptions& options,
                            const std::string& run_name, const EvaluateProgress& progress);

}  // namespace atlas
