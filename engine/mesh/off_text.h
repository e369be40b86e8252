// OFF files that carry '#' comments (anywhere, also after values, as CGAL writes and reads them),
// rewritten as the plain OFF Assimp's line reader understands.
#pragma once

#include <string>

namespace atlas {

/// The geometry of an OFF text with comments: comments and blank lines dropped, the keyword made
/// "OFF" and each vertex line cut to its 3 coordinates and each face line to its corner count and
/// indices (per-vertex normals, colours and texture coordinates, and face colours, are dropped).
/// Throws MeshError naming `path` and the line when a vertex or face line is too short.
std::string off_geometry(const std::string& path, const std::string& text);

}  // namespace atlas
