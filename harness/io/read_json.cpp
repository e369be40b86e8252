#include "io/read_json.h"

#include <fstream>
#include <stdexcept>

namespace atlas {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open " + what);
  try {
    return nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
}

nlohmann::json read_json_object(const std::string& path, const std::string& what) {
  nlohmann::json doc = read_json_file(path, what);
  if (!doc.is_object()) throw std::invalid_argument(path + ": the " + what + " must be a JSON object");
  return doc;
}

}  // namespace atlas
