#include "sim/simulate_body.h"

#include <optional>

#include "sim/step_loop.h"

namespace atlas {

double default_hull_band(const Mesh& mesh) {
  return 0.01 * (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).norm();
}

BodyRun simulate_body(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile,
                      const Platform& platform, ContactSet contacts, const SimSettings& settings) {
  const double band = default_hull_band(mesh);
  BodyRun run{build_sim_model(mesh, mp, profile, platform, contacts, band), {}, false};
  std::optional<SimModel<double>> all;
  const SimState<double> s0 = rest_state(run.model);
  TrajectoryRecorder recorder(s0, settings);
  const LoopEnd end = step_loop_with_fallback(
      run.model,
      [&]() -> const SimModel<double>& {
        all = build_sim_model(mesh, mp, profile, platform, ContactSet::kAll, band);
        return *all;
      },
      band, s0, settings, recorder, &run.hull_fallback);
  recorder.finish(end);
  if (run.hull_fallback) run.model = std::move(*all);
  run.trajectory = std::move(recorder.trajectory);
  return run;
}

}  // namespace atlas
