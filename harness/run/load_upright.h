// Load, orient and place: the mesh as every metric sees it.
#pragma once

#include <string>

#include "mesh/mesh.h"
#include "sim/physics_profile.h"

namespace atlas {

/// Loads `path`, rotates its declared `up` axis to +z, scales it (when `extent` > 0) about its
/// vertex mean so its largest bounding-box side is `extent` metres, and places it upright: lowest
/// vertex on z = 0, the profile's centre of mass above the origin. Throws MeshError or
/// std::invalid_argument.
Mesh load_upright(const std::string& path, const std::string& up, const PhysicsProfile& profile, double extent = 0);

}  // namespace atlas
