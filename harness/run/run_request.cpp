#include "harness/run/run_request.h"

#include <algorithm>
#include <filesystem>

#include "engine/io/read_json.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/platform.h"
#include "harness/run/benchmark_rows.h"
#include "harness/run/method_registry.h"

namespace atlas {
namespace {

// Whether an argument is inline JSON (it starts with '{') rather than a file name.
bool is_inline_json(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\n");
  return first != std::string::npos && text[first] == '{';
}

// --metric-params: inline JSON, or the path of a JSON file.
nlohmann::json metric_params_argument(const std::string& text) {
  if (!is_inline_json(text)) return read_json_object(text, "metric parameters");
  nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object())
    throw std::invalid_argument("--metric-params: not a JSON object {metric: {parameter: value}}: " +
                                text.substr(0, 80));
  return doc;
}

/// parse(), with a std::invalid_argument it throws prefixed by `option`.
template <class Parse>
auto named(const char* option, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(option) + ": " + e.what());
  }
}

}  // namespace

RunOptions run_options(const RunRequest& a, const Suite& suite) {
  RunOptions o;
  o.methods = !a.methods.empty() ? a.methods : !suite.methods.empty() ? suite.methods : o.methods;
  o.metrics = !a.metrics.empty() ? a.metrics : !suite.metrics.empty() ? suite.metrics : o.metrics;
  const bool clip_flags = !a.clip_model.empty() || !a.clip_image_model.empty() || !a.clip_text_model.empty();
  if (clip_flags && std::find(o.metrics.begin(), o.metrics.end(), "clip") == o.metrics.end())
    o.metrics.push_back("clip");
  o.metric_params = suite.metric_params;
  o.params_source = suite.path + ": metric_params";
  if (!a.metric_params.empty()) {
    // The given parameters (inline JSON, or a file of it) replace the suite's, metric by metric.
    const nlohmann::json given = metric_params_argument(a.metric_params);
    for (const auto& [name, params] : given.items()) o.metric_params[name] = params;
    o.params_source = is_inline_json(a.metric_params) ? "--metric-params" : a.metric_params;
  }
  if (!a.dso_engine.empty() || !a.success_rule.empty())
    o.params_source += std::string(" with") + (a.dso_engine.empty() ? "" : " --dso-engine " + a.dso_engine) +
                       (a.success_rule.empty() ? "" : " --success-rule " + a.success_rule);
  if (!a.dso_engine.empty()) {
    if (!o.metric_params.contains("dso") || !o.metric_params["dso"].is_object())
      o.metric_params["dso"] = nlohmann::json::object();
    o.metric_params["dso"]["engine"] = a.dso_engine;
  }
  if (!a.success_rule.empty()) {
    if (!o.metric_params.contains("perturbation") || !o.metric_params["perturbation"].is_object())
      o.metric_params["perturbation"] = nlohmann::json::object();
    o.metric_params["perturbation"]["success_rule"] = a.success_rule;
  }
  struct ClipFlag {
    const char* key;
    const std::string* file;
  };
  for (const auto& [key, file] : {ClipFlag{"model", &a.clip_model}, ClipFlag{"image_model", &a.clip_image_model},
                                  ClipFlag{"text_model", &a.clip_text_model}}) {
    if (file->empty()) continue;
    if (!o.metric_params.contains("clip") || !o.metric_params["clip"].is_object())
      o.metric_params["clip"] = nlohmann::json::object();
    o.metric_params["clip"][key] = *file;
    o.params_source += std::string(" with clip.") + key + " from the command line";
  }
  if (!a.dt.empty()) {
    o.params_source += " with --dt " + a.dt;
    for (const char* metric : {"trd", "perturbation"}) {
      if (!o.metric_params.contains(metric) || !o.metric_params[metric].is_object())
        o.metric_params[metric] = nlohmann::json::object();
      o.metric_params[metric]["dt"] = a.dt == "auto" ? nlohmann::json("auto") : nlohmann::json(std::stod(a.dt));
    }
  }
  for (const std::string& c : a.configs) {
    const size_t eq = c.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == c.size())
      throw std::invalid_argument("--config '" + c + "': expected METHOD=FILE, e.g. atlas3d=config.json");
    o.configs[c.substr(0, eq)] = load_method_config(c.substr(eq + 1));
  }
  o.physics.profile = named("--profile", [&] { return physics_profile(a.profile); });
  if (a.no_dt_fallback) {
    // Off for the metrics (the profile) and for every method that simulates (its dt_fallback key).
    o.physics.profile.stable_step_fallback = false;
    for (const std::string& m : o.methods) {
      MethodConfig& config = o.configs[m];
      if (make_method(m)->resolved_config(config).contains("dt_fallback")) config.values["dt_fallback"] = false;
    }
  }
  o.physics.platform = named("--platform", [&] { return parse_platform(a.platform); });
  o.physics.contacts = named("--contacts", [&] { return parse_contact_set(a.contacts); });
  if (o.physics.contacts == ContactSet::kHull && !o.physics.platform.hull_contacts_suffice())
    throw std::invalid_argument("--contacts hull is not exact on " + a.platform + "; use auto or all");
  o.shard = parse_shard(a.shard);
  o.force = a.force;
  for (const std::string& m : o.methods) {
    const std::string wants = make_method(m)->judged_under();
    if (!wants.empty() && wants != o.physics.profile.name && !a.any_profile)
      throw std::invalid_argument("method " + m + " must be judged under profile " + wants + ", not " +
                                  o.physics.profile.name +
                                  " (e.g. Warp's unsigned tetrahedra count its cavity as extra "
                                  "volume): run it with --profile " +
                                  wants + ", or pass --any-profile to judge it anyway");
  }
  return o;
}

}  // namespace atlas
