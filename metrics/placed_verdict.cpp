#include "metrics/placed_verdict.h"

#include <exception>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/sim/no_verdict.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/standing.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"

namespace atlas {

PlacedVerdict placed_verdict(Mesh mesh, const PhysicsProfile& profile, double support_fraction) {
  PlacedVerdict out;
  place_upright(mesh, mass_properties(mesh, profile.mass, profile.density).com);
  const MassProperties mp = mass_properties(mesh, profile.mass, profile.density);
  out.margin_rad = static_stability_in_band(mesh.V, mp.com, support_fraction).margin_rad;
  if (out.margin_rad <= 0) return out;
  SimSettings settings;
  settings.dt = default_step(profile);
  try {
    const PlacedBody body(mesh, mp, profile, ground_plane());
    const BodyRun run = body.record(0, 0, body.resolved(settings));
    out.trd = trd(run.trajectory);
    out.dt = run.dt;
    out.stable_step_fallback = run.stable_step_fallback;
  } catch (const std::exception& e) {
    out.trd = -1;
    out.error = std::string(error_kind_of(e)) + ": " + e.what();
    return out;
  }
  out.stands = stands_as_placed(out.trd, true);
  return out;
}

}  // namespace atlas
