#include "methods/method.h"

#include <chrono>

namespace atlas {

Mesh Method::refine(const Mesh& upright, const MethodConfig& config, RefineLog* log) const {
  const auto start = std::chrono::steady_clock::now();
  RefineLog scratch;  // a caller that wants no log still gets the method's checks and stop rules
  RefineLog& out = log != nullptr ? *log : scratch;
  out.method = name();
  out.config = resolved_config(config);
  Mesh refined = refine_impl(upright, config, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return refined;
}

}  // namespace atlas
