// Reading a JSON input file (a suite, a config, a prompt set, a gate) with errors that name it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace atlas {

/// The JSON document in `path` (comments allowed). Throws std::invalid_argument naming the file
/// and `what` it should be ("prompt set", "gate file", ...) when it cannot be opened or parsed.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// read_json_file, and the document must be a JSON object.
nlohmann::json read_json_object(const std::string& path, const std::string& what);

}  // namespace atlas
