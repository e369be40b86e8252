// The declared up axis of a mesh file and the proper rotation that makes it +z (docs/protocol.md §1.2).
#pragma once

#include <Eigen/Core>
#include <string>

#include "mesh/mesh.h"

namespace atlas {

/// Parses "+x", "-x", "+y", "-y", "+z", "-z" (a bare "x" means "+x"); throws std::invalid_argument.
Eigen::Vector3d parse_up_axis(const std::string& text);

/// The rotation (det +1, never a mirror) that takes the unit axis `up` to +z.
Eigen::Matrix3d rotation_to_z_up(const Eigen::Vector3d& up);

/// Rotates the mesh in place so that its declared up axis becomes +z; winding is unchanged.
void orient_z_up(Mesh& mesh, const std::string& up);

}  // namespace atlas
