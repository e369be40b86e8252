#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/io/read_json.h"
#include "methods/method.h"

namespace atlas {

MethodConfig load_method_config(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::invalid_argument(path + ": no such config file");
  MethodConfig c;
  c.source = path;
  c.values = read_json_object(path, "config");
  return c;
}

}  // namespace atlas
