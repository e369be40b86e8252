// What a refinement did to a mesh: whether it stands before and after, and what it cost in shape.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/mesh/mesh.h"
#include "engine/sim/physics_profile.h"

namespace atlas {

/// Whether `m` stands, cheaply: static margin (support band 0.5 % of the height, as evaluate) and
/// TRD over 2 s on the ground plane, the mesh first put back upright (lowest vertex on z = 0,
/// centre of mass over the origin); and its exact volume. Keys: trd, standable_static,
/// stability_margin_rad, volume.
nlohmann::json stand_summary(Mesh m, const PhysicsProfile& profile);

/// Below this fraction of its bounding box's volume a shape's own volume is too small to read a
/// volume change against: the report reads it against the box (docs/commands.md: the report).
constexpr double kThinVolumeFraction = 0.01;

/// The refinement's cost: symmetric Chamfer and Hausdorff distances between the surfaces (also as
/// fractions of the input's bounding-box diagonal), the volume change in percent of the input's
/// (both put upright under `profile` first; volume_change_reported_percent: of the bounding box's
/// volume instead when the input's is under kThinVolumeFraction of it, volume_change_basis says
/// which), whether vertex order, faces and UVs were kept, and
/// DSO's F-score and Chamfer of the refined mesh against the input (metrics/dso_geometry:
/// fscore_dso, chamfer_dso, and dso_geometry with its parts and constants).
nlohmann::json refine_cost(const Mesh& input, const Mesh& refined, const PhysicsProfile& profile);

}  // namespace atlas
