// The interface every refinement method implements (baseline, atlas3d, cut-plane, or a user's
// own): an upright mesh in, a refined mesh out. A method that moves vertices keeps their order,
// faces and UVs, so that textures stay attached; one that changes the topology (cut-plane) keeps
// the order of the vertices it keeps with their UVs and appends new ones, and its log says so.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/mesh/mesh.h"
#include "methods/refine_log.h"

namespace atlas {

/// A method's settings as read from a config file (or none): the raw JSON object and where it
/// came from, for error messages. Each method reads the keys it knows and rejects the others.
struct MethodConfig {
  nlohmann::json values = nlohmann::json::object();
  std::string source = "(default config)";
};

/// Reads a JSON config file. Throws std::invalid_argument naming the file when it is missing or
/// is not a JSON object.
MethodConfig load_method_config(const std::string& path);

/// A way of making a mesh stand.
class Method {
 public:
  virtual ~Method() = default;

  /// The name make_method knows it by.
  virtual std::string name() const = 0;

  /// Every value refine would use with `config` (defaults filled in). Throws std::invalid_argument
  /// naming config.source and the key for an unknown key or a bad value.
  virtual nlohmann::json resolved_config(const MethodConfig& config) const = 0;

  /// The refined mesh of `upright` (z up, lowest vertex on z = 0; docs/protocol.md §1.3), in the same frame.
  /// The result keeps upright's vertices' order and UVs (see the file comment). `log` (may be null) receives
  /// the method's name, the config used (resolved_config), what refine_impl records (losses per
  /// iteration, timings, why it stopped) and the whole wall time.
  Mesh refine(const Mesh& upright, const MethodConfig& config, RefineLog* log) const;

  /// The physics profile its results must be judged under ("": any); `run` refuses another one
  /// unless told otherwise.
  virtual std::string judged_under() const { return ""; }

 protected:
  /// The method itself: refines `upright` under `config`, recording into `log` its iterations,
  /// `changes` and `stop_reason` (refine has filled in the name and config, and times the whole).
  virtual Mesh refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& log) const = 0;
};

}  // namespace atlas
