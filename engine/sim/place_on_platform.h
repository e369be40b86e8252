// Putting a body on a platform: turned with the surface it stands on, lowest point touching.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/mesh/mesh.h"
#include "engine/sim/platform.h"

namespace atlas {

/// The rotation that turns an upright body (z up) to stand on the platform: for a plane, the
/// rotation taking +z to its normal (R_y(θ) for incline:θ); the identity for a sphere (the body
/// sits on its top).
Eigen::Quaterniond platform_alignment(const Platform& platform);

/// Where the centre of mass goes so that a body whose points are `rel` (3 by #P, world
/// orientation, relative to the centre of mass) rests on the platform from above, touching it
/// at its lowest point: on the normal through `platform.point` for a plane, on the vertical
/// through the sphere's top for a sphere. Throws std::invalid_argument when no point can touch.
Eigen::Vector3d resting_com(const Platform& platform, const Eigen::Matrix3Xd& rel);

/// The upright mesh (centre of mass `com`) turned by platform_alignment about its centre of mass
/// and moved onto the platform with resting_com. Vertex order, faces and UVs are kept.
Mesh place_on_platform(const Mesh& upright, const Eigen::Vector3d& com, const Platform& platform);

}  // namespace atlas
