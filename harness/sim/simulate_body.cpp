#include "sim/simulate_body.h"

namespace atlas {

double default_hull_band(const Mesh& mesh) {
  return 0.01 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

BodyRun simulate_body(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                      const Platform& platform, ContactSet contacts, const SimSettings& settings) {
  const double band = default_hull_band(mesh);
  BodyRun run{build_sim_model(mesh, mp, profile, platform, contacts, band), {}, false};
  run.trajectory = simulate(run.model, rest_state(run.model), settings);
  if (run.model.contacts == "hull" && run.trajectory.max_depth >= band) {
    run.model = build_sim_model(mesh, mp, profile, platform, ContactSet::kAll, band);
    run.trajectory = simulate(run.model, rest_state(run.model), settings);
    run.hull_fallback = true;
  }
  return run;
}

}  // namespace atlas
