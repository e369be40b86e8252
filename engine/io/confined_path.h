// The files a mesh refers to (glTF buffers and images, OBJ material libraries and textures) are
// read only from the mesh's own folder or below it. A reference that leaves it, by an absolute
// path, by "..", or through a symbolic link that points out, would let a downloaded mesh read any
// file of the machine back out as its vertices.
#pragma once

#include <string>

namespace atlas {

/// Whether `path`, every symbolic link resolved, lies in `folder` (resolved too) or below it.
/// A path that does not exist yet counts by where its existing part resolves to.
bool lies_within(const std::string& path, const std::string& folder);

/// The folder a file's relative references resolve against ("." for a bare file name).
std::string folder_of(const std::string& file);

/// Whether a reference to a file that does not exist is an error (a buffer, whose bytes the mesh
/// needs) or left to the caller (a texture or material library, without which it renders grey).
enum class IfMissing { kRefuse, kAllow };

/// The file that `reference`, as written inside `owner`, names: relative to owner's folder, or an
/// absolute path. Throws FileError naming `owner` and the reference when it lies outside owner's
/// folder, or exists but is not a regular file (a folder, a FIFO, a device, ...), or (kRefuse) is
/// missing; returns "" for a missing file under kAllow. `role` says what refers to it in the
/// message ("buffer 0's uri", "mtllib").
std::string resolve_reference(const std::string& owner, const std::string& reference, const std::string& role,
                              IfMissing missing = IfMissing::kRefuse);

}  // namespace atlas
