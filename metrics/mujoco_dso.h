// DSO's stability protocol run in MuJoCo itself, through its C API, as DSO's script runs it:
// the mesh welded, centred, scaled and dropped as a free body with MuJoCo's default soft contacts.
#pragma once

#include <string>

#include "engine/mesh/mesh.h"
#include "metrics/dso_protocol.h"

namespace atlas {

/// True when this build links MuJoCo (scripts/setup.sh installs the pinned wheel).
bool mujoco_available();

/// The linked MuJoCo's version string ("4.1.0"), or "none" when the build has no MuJoCo.
std::string mujoco_version();

/// The MJCF DSO's script builds for `mesh`: vertices welded to 8 decimals (unreferenced ones
/// dropped, in the order of their rounded coordinates), centred on their mean, scaled so the
/// largest absolute coordinate is 0.5, lifted to z >= 0, printed "%.6f"; one free body, a ground plane.
std::string dso_model_xml(const Mesh& mesh);

/// The protocol in MuJoCo: settings.T seconds at settings.dt (`while time < T: mj_step`), the score
/// 2 acos(w) of the final quaternion. Throws std::runtime_error naming MuJoCo's error, when the
/// state stops being finite, or when the build has no MuJoCo.
DsoResult dso_protocol_mujoco(const Mesh& mesh, const DsoSettings& settings);

}  // namespace atlas
