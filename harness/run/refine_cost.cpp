#include "harness/run/refine_cost.h"

#include <cmath>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/sim/placed_body.h"
#include "metrics/static_stability.h"
#include "metrics/surface_distance.h"
#include "metrics/trd.h"

namespace atlas {
namespace {

// The enclosed volume of `m` put back upright as stand_summary puts it (the same translation, so
// the same rounding).
double upright_volume(Mesh m, const PhysicsProfile& profile) {
  place_upright(m, mass_properties(m, profile.mass, profile.density).com);
  return enclosed_volume(m);
}

}  // namespace

nlohmann::json stand_summary(Mesh m, const PhysicsProfile& profile) {
  const MassProperties mp0 = mass_properties(m, profile.mass, profile.density);
  place_upright(m, mp0.com);
  const MassProperties mp = mass_properties(m, profile.mass, profile.density);
  const StaticStability st = static_stability_in_band(m.V, mp.com, 0.005);
  const BodyRun run = simulate_body(m, mp, profile, ground_plane(), ContactSet::kAuto, SimSettings{});
  return {{"trd", trd(run.trajectory)},
          {"standable_static", st.standable},
          {"stability_margin_rad", st.margin_rad},
          {"volume", enclosed_volume(m)}};
}

nlohmann::json refine_cost(const Mesh& input, const Mesh& refined, const PhysicsProfile& profile) {
  const SurfaceDistance d = surface_distance(input, refined);
  const double v0 = upright_volume(input, profile), v1 = upright_volume(refined, profile);
  return {{"chamfer", d.chamfer},
          {"hausdorff", d.hausdorff},
          {"diagonal", d.diagonal},
          {"chamfer_fraction_of_diagonal", d.chamfer / d.diagonal},
          {"hausdorff_fraction_of_diagonal", d.hausdorff / d.diagonal},
          {"volume_change_percent", v0 != 0 ? 100 * (v1 - v0) / std::abs(v0) : 0.0},
          {"vertex_order_kept", refined.V.rows() == input.V.rows() && refined.F == input.F &&
                                    refined.UV.rows() == input.UV.rows() && refined.UV == input.UV}};
}

}  // namespace atlas
