// Reading Wavefront OBJ ourselves: Assimp renumbers an OBJ's vertices in the order faces first use
// them and reads them as float32, which would break the promise that a refined mesh keeps the
// input's vertex order (and so its texture attachment) and full precision.
#pragma once

#include <cstddef>
#include <string>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The most corners one face may have (a longer polygon is refused, so that a file's size bounds
/// the memory a face takes).
inline constexpr size_t kMaxFaceCorners = 65536;

/// Reads the `v`, `vt` and `f` lines of an OBJ file (polygons fan-triangulated, negative indices
/// relative, `v/vt/vn` forms). V keeps the file's vertex order and double precision; UV (#V by 2)
/// holds each vertex's texture coordinate when faces give them. A position used with two
/// different texture coordinates (a UV seam) is split: the first pairing keeps the vertex's index
/// and each further pairing becomes a copy appended after the file's vertices. Other statements
/// (vn, o, g, s, l, p) are ignored; a UTF-8 byte-order mark is skipped; a word starting with '#'
/// ends a statement. Every number must be a whole word ("0xyz" and "3.1+e2" are refused). Throws
/// MeshError naming the file, line and column for malformed statements, numbers that are not
/// finite (nan, inf, 1e400), out-of-range indices, faces over kMaxFaceCorners, or no triangles.
/// `bytes` is the file's content, already read. The `mtllib` and its `map_Kd` are resolved inside
/// the file's folder (resolve_reference); one that points out of it or is not a regular file is
/// refused, a missing one leaves the mesh untextured (the renderer warns).
Mesh load_obj(const std::string& path, const std::string& bytes);

}  // namespace atlas
