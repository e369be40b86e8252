#include "metrics/dso_protocol.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/sim/placed_body.h"
#include "engine/sim/tilt.h"

namespace atlas {

DsoEngine parse_dso_engine(const std::string& text) {
  if (text == "mujoco") return DsoEngine::kMujoco;
  if (text == "native") return DsoEngine::kNative;
  throw std::invalid_argument("unknown DSO engine '" + text + "' (known: mujoco, native)");
}

DsoResult dso_protocol(const Mesh& mesh, const PhysicsProfile& profile, const DsoSettings& settings) {
  Mesh m = mesh;
  const Eigen::RowVector3d mean = m.V.colwise().mean();
  m.V.rowwise() -= mean;
  m.centroid_origin -= mean.transpose();
  const double extent = m.V.cwiseAbs().maxCoeff();
  if (extent > 0) {
    m.V *= 0.5 / extent;
    m.centroid_origin *= 0.5 / extent;
  }
  const double lowest = m.V.col(2).minCoeff();
  m.V.col(2).array() -= lowest;
  m.centroid_origin.z() -= lowest;
  const MassProperties mp = mass_properties(m, profile.mass, profile.density);
  SimSettings sim;
  sim.dt = settings.dt;
  sim.T = settings.T;
  const BodyRun run = simulate_body(m, mp, profile, ground_plane(), ContactSet::kHull, sim);
  const Eigen::Quaterniond& q = run.trajectory.states.back().q;
  DsoResult r;
  r.angle_deg = 2.0 * std::acos(std::clamp(q.w(), -1.0, 1.0)) * 180.0 / M_PI;
  r.tilt_deg = tilt_deg(run.trajectory.states.front().q, q);
  r.unstable = r.angle_deg > settings.threshold_deg;
  r.dt = run.dt;
  r.stable_step_fallback = run.stable_step_fallback;
  return r;
}

}  // namespace atlas
