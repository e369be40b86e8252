#include "harness/run/refine_cost.h"

#include <cmath>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/sim/placed_body.h"
#include "metrics/dso_geometry.h"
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

// The volume of the axis-aligned bounding box of `m`.
double box_volume(const Mesh& m) {
  if (m.V.rows() == 0) return 0;
  return (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).prod();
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
  // A shape whose own volume is under 1 % of its bounding box's (thin, or open) has its volume
  // change read against the box: against its own volume a small change is thousands of percent.
  const double box = box_volume(input);
  const bool against_box = std::abs(v0) < kThinVolumeFraction * box;
  const double basis = against_box ? box : std::abs(v0);
  const DsoGeometrySettings gs;
  const DsoGeometry g = dso_geometry(refined, input, gs);
  return {{"chamfer", d.chamfer},
          {"fscore_dso", g.fscore},
          {"chamfer_dso", g.chamfer},
          {"dso_geometry",
           {{"precision", g.precision},
            {"recall", g.recall},
            {"icp_iterations", g.icp_iterations},
            {"samples", gs.samples},
            {"tau", gs.tau},
            {"icp_threshold", gs.icp_threshold},
            {"icp_iterations_at_most", gs.icp_iterations},
            {"seed", gs.seed},
            {"frame", "each mesh's bounding box centred, largest side 1 (DSO's evaluate_geometry.py)"}}},
          {"hausdorff", d.hausdorff},
          {"diagonal", d.diagonal},
          {"chamfer_fraction_of_diagonal", d.chamfer / d.diagonal},
          {"hausdorff_fraction_of_diagonal", d.hausdorff / d.diagonal},
          {"volume_change_percent", v0 != 0 ? 100 * (v1 - v0) / std::abs(v0) : 0.0},
          {"bounding_box_volume", box},
          {"volume_change_basis", against_box ? "bounding box" : "volume"},
          {"volume_change_reported_percent", basis > 0 ? 100 * (v1 - v0) / basis : 0.0},
          {"vertex_order_kept", refined.V.rows() == input.V.rows() && refined.F == input.F &&
                                    refined.UV.rows() == input.UV.rows() && refined.UV == input.UV}};
}

}  // namespace atlas
