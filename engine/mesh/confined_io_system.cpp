#include "engine/mesh/confined_io_system.h"

#include <filesystem>
#include <memory>

#include <assimp/DefaultIOStream.h>
#include <assimp/MemoryIOWrapper.h>

#include "engine/io/confined_path.h"
#include "engine/io/file_error.h"
#include "engine/io/regular_file.h"
#include "engine/io/text_excerpt.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// Assimp's stdio stream over a file this system opened and checked.
class CheckedFileStream : public Assimp::DefaultIOStream {
 public:
  CheckedFileStream(std::FILE* f, const std::string& name) : Assimp::DefaultIOStream(f, name) {}
};

std::string normal_absolute(const std::string& file) {
  std::error_code ec;
  const fs::path p = fs::absolute(file, ec);
  return (ec ? fs::path(file) : p).lexically_normal().string();
}

}  // namespace

ConfinedIOSystem::ConfinedIOSystem(std::string mesh_path, const std::string& bytes)
    : mesh_path_(std::move(mesh_path)), mesh_key_(normal_absolute(mesh_path_)), bytes_(bytes) {}

bool ConfinedIOSystem::is_mesh(const std::string& file) const { return normal_absolute(file) == mesh_key_; }

bool ConfinedIOSystem::Exists(const char* file) const {
  if (file == nullptr) return false;
  if (is_mesh(file)) return true;
  if (!lies_within(file, folder_of(mesh_path_))) return false;
  try {
    (void)open_regular_file(file);
    return true;
  } catch (const FileError&) {
    return false;
  }
}

Assimp::IOStream* ConfinedIOSystem::Open(const char* file, const char* mode) {
  if (file == nullptr) return nullptr;
  const std::string name = file;
  if (mode == nullptr || mode[0] != 'r') {
    refusals_.push_back({quoted_excerpt(name, 80) + ": opened for writing while reading a mesh", true});
    return nullptr;
  }
  if (is_mesh(name))  // (Assimp's protocol, as below)
    return new Assimp::MemoryIOStream(reinterpret_cast<const uint8_t*>(bytes_.data()), bytes_.size(), false);
  if (!lies_within(name, folder_of(mesh_path_))) {
    refusals_.push_back({quoted_excerpt(name, 80) + ": outside the mesh's folder (" + folder_of(mesh_path_) +
                             "); a mesh may refer only to files in its own folder or below it",
                         true});
    return nullptr;
  }
  try {
    RegularFile opened = open_regular_file(name);
    // Assimp's protocol: the stream is Assimp's until it hands it back to Close.
    return new CheckedFileStream(opened.release_as_stdio(), name);
  } catch (const FileError& e) {
    std::error_code ec;
    const bool missing = std::filesystem::symlink_status(name, ec).type() == std::filesystem::file_type::not_found;
    refusals_.push_back({quoted_excerpt(name, 80) + ": " + e.problem(), !missing});
    return nullptr;
  }
}

const std::string* ConfinedIOSystem::first_refusal(bool failed) const {
  for (const Refusal& r : refusals_)
    if (r.always || failed) return &r.what;
  return nullptr;
}

void ConfinedIOSystem::Close(Assimp::IOStream* stream) { delete stream; }

}  // namespace atlas
