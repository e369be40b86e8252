// Load, orient and place: the mesh as every metric sees it.
#pragma once

#include <string>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/mesh.h"

namespace atlas {

/// Rotates `mesh` (as a file gives it) so its declared `up` axis is +z, scales it (when `extent` >
/// 0) about its vertex mean so its largest bounding-box side is `extent` metres, and places it
/// upright: lowest vertex on z = 0, the centre of mass of `convention` above the origin. Sets
/// centroid_origin: for an open surface the ground point under the mesh's centroid_origin (a
/// file's origin, where Atlas3D's code takes its centroid), for a closed one the vertex mean's.
/// Throws MeshError naming mesh.source or std::invalid_argument.
void make_upright(Mesh& mesh, const std::string& up, MassConvention convention, double extent = 0);

/// The point the atlas3d convention's centroid of `mesh` is taken about (docs/protocol.md §2.3): for
/// an open surface the ground point (lowest z) under its centroid_origin, for a closed one the
/// ground point under its vertex mean.
Eigen::Vector3d atlas3d_centroid_point(const Mesh& mesh);

/// Moves an upright `mesh` sideways so that its centroid_origin (the point the atlas3d centroid is
/// taken about) is over the origin; the lowest vertex stays on z = 0. The frame Atlas3D's own code
/// computes in: an open surface written in it is the same body when its file is read again.
void to_atlas3d_frame(Mesh& mesh);

/// load_mesh(path), then make_upright: the mesh as every metric sees it.
Mesh load_upright(const std::string& path, const std::string& up, MassConvention convention, double extent = 0);

}  // namespace atlas
