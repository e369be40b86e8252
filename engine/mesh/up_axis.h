// The declared up axis of a mesh file and the proper rotation that makes it +z (docs/protocol.md §1.2).
#pragma once

#include <string>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Parses "+x", "-x", "+y", "-y", "+z", "-z" (a bare "x" means "+x"); throws std::invalid_argument.
Eigen::Vector3d parse_up_axis(const std::string& text);

/// The rotation (det +1, never a mirror) that takes the unit axis `up` to +z.
Eigen::Matrix3d rotation_to_z_up(const Eigen::Vector3d& up);

/// The rotation of an orientation "AXIS" or "AXIS@LEAN_AXIS:DEGREES" ("+y@x:8"): AXIS to +z, then
/// a turn of DEGREES (within ±90) about the +x or +y axis, right-handed, so that a mesh can be made
/// to lean (a standing figure tipped onto its toes). Throws std::invalid_argument naming the text.
Eigen::Matrix3d parse_orientation(const std::string& text);

/// Rotates the mesh in place by parse_orientation(up): its declared up axis becomes +z (then the
/// lean, if given); winding is unchanged.
void orient_z_up(Mesh& mesh, const std::string& up);

}  // namespace atlas
