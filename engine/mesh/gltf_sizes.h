// What a glTF or GLB file declares, checked against what it holds before Assimp sees it: the GLB
// container's lengths, each buffer's byteLength against the bytes behind it (the BIN chunk, a data
// URI, or a file in the mesh's folder), each bufferView against its buffer, each accessor's count
// against its bufferView, and every triangle index against the vertices it may name. Assimp
// allocates what a file declares before it reads it (4.2 GB for a 616-byte GLB), clamps or drops
// bad indices without a word, and opens whatever a uri names; each of these is refused here with
// a message that names the field.
#pragma once

#include <string>

namespace atlas {

/// Checks the glTF (`glb` false: JSON text) or GLB (`glb` true) file at `path`, whose content is
/// `bytes`. External references must resolve inside the file's folder (see resolve_reference).
/// Throws MeshError naming the file, the element (buffer 0, accessor 3, ...) and what is wrong.
void check_gltf_sizes(const std::string& path, const std::string& bytes, bool glb);

}  // namespace atlas
