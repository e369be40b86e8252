// Reading a JSON input file (a suite, a config, a prompt set, a gate) with errors that name it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/io/regular_file.h"

namespace atlas {

/// The most bytes an input JSON file may have unless its reader says otherwise.
inline constexpr uintmax_t kLargestJsonInput = 64 * kMegabyte;

/// The most bytes a prompt file (a prompt set, a prompt library, a threestudio config) may have:
/// DreamFusion's 415 prompts take 40 kB, so a larger file is not one.
inline constexpr uintmax_t kLargestPromptFile = kMegabyte;

/// The JSON document in `path` (comments allowed), a regular file of at most `limit` bytes. Throws
/// std::invalid_argument naming the file and `what` it should be ("prompt set", "gate file", ...)
/// when it cannot be opened, is larger, or cannot be parsed.
nlohmann::json read_json_file(const std::string& path, const std::string& what, uintmax_t limit = kLargestJsonInput);

/// read_json_file, and the document must be a JSON object.
nlohmann::json read_json_object(const std::string& path, const std::string& what, uintmax_t limit = kLargestJsonInput);

}  // namespace atlas
