#include "methods/atlas3d/stand_check.h"

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "metrics/perturbation_success.h"
#include "metrics/trd.h"

namespace atlas {

StandCheck check_standing(const Mesh& upright, const PhysicsProfile& profile, const StandCheckSettings& settings) {
  Mesh m = upright;
  place_upright(m, mass_properties(m, profile.mass, profile.density).com);
  const MassProperties mp = mass_properties(m, profile.mass, profile.density);
  StandCheck out;
  const PlacedBody body(m, mp, profile, ground_plane());
  out.trd = trd(body.record(0, 0, SimSettings{}).trajectory);
  PerturbationSettings ps;
  ps.phi_max = {settings.phi_max};
  ps.trials = settings.trials;
  out.success = perturbation_sweep(body, settings.tilt_key, ps).success_rate[0];
  out.passed = out.trd < settings.trd_below && out.success >= settings.success_at_least;
  return out;
}

}  // namespace atlas
