#include "methods/baseline/baseline_method.h"

#include <stdexcept>

namespace atlas {

nlohmann::json BaselineMethod::resolved_config(const MethodConfig& config) const {
  if (!config.values.is_object()) throw std::invalid_argument(config.source + ": the config must be a JSON object");
  for (const auto& [key, value] : config.values.items()) {
    (void)value;
    throw std::invalid_argument(config.source + ": unknown key '" + key + "' (the baseline method has no settings)");
  }
  return nlohmann::json::object();
}

Mesh BaselineMethod::refine_impl(const Mesh& upright, const MethodConfig&, RefineLog& log) const {
  log.stop_reason = "unchanged";
  return upright;
}

}  // namespace atlas
