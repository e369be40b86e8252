// The baseline method: the input unchanged (what the paper's Magic3D column is).
#pragma once

#include "methods/method.h"

namespace atlas {

/// Returns the upright mesh as given; its config must be empty.
class BaselineMethod : public Method {
 public:
  /// "baseline".
  std::string name() const override { return "baseline"; }
  /// {} (the baseline has no settings); any key is an error naming the file.
  nlohmann::json resolved_config(const MethodConfig& config) const override;

 protected:
  /// A copy of `upright`; the log gets no iterations and stop_reason "unchanged".
  Mesh refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const override;
};

}  // namespace atlas
