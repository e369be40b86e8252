// Assimp's file access for one mesh file. The mesh itself is served from the bytes the loader has
// already read and checked; any other file Assimp asks for (a glTF buffer or image, a material
// library, ...) must lie in the mesh's folder or below it and be a regular file, opened without
// blocking. Each refusal is kept, so the loader can name the reference instead of Assimp's guess.
#pragma once

#include <string>
#include <vector>

#include <assimp/IOSystem.hpp>

namespace atlas {

/// The file system as Assimp sees it while reading the mesh at `mesh_path`.
class ConfinedIOSystem : public Assimp::IOSystem {
 public:
  /// `bytes` are served as the content of `mesh_path`; they must outlive the import.
  ConfinedIOSystem(std::string mesh_path, const std::string& bytes);

  /// Whether `file` would be opened.
  bool Exists(const char* file) const override;
  /// '/'.
  char getOsSeparator() const override { return '/'; }
  /// The mesh's bytes, or another file when it may be read; null (and a refusal kept) otherwise.
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;
  /// Closes a stream this system opened.
  void Close(Assimp::IOStream* stream) override;

  /// The first refusal that ends the import, "'<file>': <reason>": one of a file outside the folder
  /// or not a regular file always; one of a missing file only when the import failed (`failed`),
  /// since readers probe for optional files. Null when there is none.
  const std::string* first_refusal(bool failed) const;

 private:
  struct Refusal {
    std::string what;
    bool always;  // outside the folder, or not a regular file
  };
  bool is_mesh(const std::string& file) const;
  std::string mesh_path_;
  std::string mesh_key_;  // the mesh's path made absolute and normal, to recognise it
  const std::string& bytes_;
  std::vector<Refusal> refusals_;
};

}  // namespace atlas
