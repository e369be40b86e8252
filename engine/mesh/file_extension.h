// A mesh file's format as its name says it.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace atlas {

/// The extension of `path`, dot included, lower-cased (".obj" for "Figure.OBJ"; "" for none).
inline std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace atlas
