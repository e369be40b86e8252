// Atlas3D as a refinement method: the loop of refine_atlas3d behind the Method interface, restarted
// under other settings when its result does not stand.
#pragma once

#include <memory>

#include "methods/atlas3d/guidance.h"
#include "methods/method.h"

namespace atlas {

/// Atlas3D in post-processing mode; `guidance` (default: the null guidance) is where an external
/// SDS gradient joins the loop.
class Atlas3dMethod : public Method {
 public:
  /// With the null guidance.
  Atlas3dMethod() : guidance_(std::make_shared<Guidance>()) {}
  /// With an external guidance (must not be null).
  explicit Atlas3dMethod(std::shared_ptr<Guidance> guidance) : guidance_(std::move(guidance)) {}

  /// "atlas3d".
  std::string name() const override { return "atlas3d"; }
  /// to_json(refine_config_from_json(config)): every value, readable back as a config file.
  nlohmann::json resolved_config(const MethodConfig& config) const override;

 protected:
  /// refine_atlas3d with the config read from `config`; a result that fails the config's stand
  /// check is refined again from the input under each restart in turn (RefineConfig::restarts).
  Mesh refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const override;

 private:
  std::shared_ptr<Guidance> guidance_;
};

}  // namespace atlas
