// How an ingested suite names its mesh files: relative to the suite's own folder.
#pragma once

#include <filesystem>
#include <string>

namespace atlas {

/// `mesh` relative to `base` (both made canonical first), or its absolute path when that fails.
std::string path_relative_to(const std::filesystem::path& mesh, const std::filesystem::path& base);

}  // namespace atlas
