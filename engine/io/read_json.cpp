#include "engine/io/read_json.h"

#include <stdexcept>

#include "engine/io/file_error.h"

namespace atlas {

nlohmann::json read_json_file(const std::string& path, const std::string& what, uintmax_t limit) {
  std::string bytes;
  try {
    bytes = read_regular_file(path, limit, what);
  } catch (const FileError& e) {
    throw std::invalid_argument(path + ": cannot read the " + what + ": " + e.problem());
  }
  try {
    return nlohmann::json::parse(bytes, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number past double (1e400)
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
}

nlohmann::json read_json_object(const std::string& path, const std::string& what, uintmax_t limit) {
  nlohmann::json doc = read_json_file(path, what, limit);
  if (!doc.is_object()) throw std::invalid_argument(path + ": the " + what + " must be a JSON object");
  return doc;
}

}  // namespace atlas
