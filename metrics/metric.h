// The seam every metric of the benchmark plugs into: a metric declares its parameters and the
// keys of its part of an item's record, and computes that part for one placed mesh.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"

namespace atlas {

/// What a metric reads: one mesh in its upright placement (z up, lowest vertex on z = 0, centre
/// of mass over the origin) and the physics it is judged under.
struct MetricInput {
  std::string id;  ///< the item's id (perturbation draws are keyed by it)
  const Mesh& upright;
  const MassProperties& mass;  ///< of `upright`, under `profile`
  const PhysicsProfile& profile;
  const Platform& platform;  ///< what the simulated metrics stand the body on
  ContactSet contacts;       ///< contact candidates of the simulated metrics
  std::string files_root;    ///< the results store's folder, where a metric may write files (render); empty: none
  std::string prompt;        ///< the text prompt the mesh stands for (clip); empty: none
};

/// The key of a simulated metric's part that says its run fell back to the body's stable step
/// (PhysicsProfile::stable_step_fallback): true when the asked-for step was flagged
/// integration_unstable. The record keeps one such key, true when any metric's was.
inline constexpr char kAuthorsDtUnstable[] = "authors_dt_unstable";

/// One metric of the benchmark (static, trd, dso, perturbation, ...).
class Metric {
 public:
  virtual ~Metric() = default;

  /// The name make_metric knows it by.
  virtual std::string name() const = 0;

  /// Every parameter value it uses, defaults filled in (recorded in run.json and in item keys).
  virtual nlohmann::json parameters() const = 0;

  /// The keys of its part of the record (each is null in the record of an item that failed).
  virtual std::vector<std::string> keys() const = 0;

  /// Its part of the record for one mesh: an object with every key of keys() (null where not measured).
  virtual nlohmann::json evaluate(const MetricInput& in) const = 0;
};

}  // namespace atlas
