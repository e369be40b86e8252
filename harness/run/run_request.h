// A run as its command states it, and the RunOptions it comes to over the suite's own defaults.
#pragma once

#include <string>
#include <vector>

#include "harness/run/benchmark_run.h"
#include "harness/run/suite.h"

namespace atlas {

/// The command's values as given, before they meet the suite (empty: the suite's, else the default).
struct RunRequest {
  std::vector<std::string> methods, metrics;
  std::vector<std::string> configs;  ///< METHOD=FILE, each a method's JSON config
  std::string metric_params;         ///< inline JSON, or the path of a JSON file; replaces the suite's per metric
  std::string dso_engine, success_rule;
  std::string clip_model, clip_image_model, clip_text_model;
  std::string profile = "atlas3d", platform = "plane", contacts = "auto", shard = "1/1";
  std::string dt;                ///< seconds or "auto": the trd and perturbation metrics' step; empty: theirs
  bool no_dt_fallback = false;   ///< PhysicsProfile::stable_step_fallback off, and every method's dt_fallback
  bool force = false;
  bool any_profile = false;  ///< let a method be judged under another profile than its own
};

/// The options of `request` for `suite`: methods, metrics and metric parameters over the suite's
/// (dso.engine, perturbation.success_rule and clip's models set on top), configs read, physics,
/// shard. Throws std::invalid_argument naming the option for a bad value, a config file that does
/// not read, or a method judged under another profile than its own without `any_profile`.
RunOptions run_options(const RunRequest& request, const Suite& suite);

}  // namespace atlas
