// Load, orient and place: the mesh as every metric sees it.
#pragma once

#include <string>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/mesh.h"

namespace atlas {

/// Loads `path`, rotates its declared `up` axis to +z, scales it (when `extent` > 0) about its
/// vertex mean so its largest bounding-box side is `extent` metres, and places it upright: lowest
/// vertex on z = 0, the centre of mass of `convention` above the origin. Sets centroid_origin: for
/// an open surface the ground point under the file's origin (where Atlas3D's code takes its
/// centroid), for a closed one the vertex mean's. Throws MeshError or std::invalid_argument.
Mesh load_upright(const std::string& path, const std::string& up, MassConvention convention, double extent = 0);

}  // namespace atlas
