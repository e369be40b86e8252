#include "harness/run/evaluate_mesh.h"

#include <exception>

#include "engine/mesh/load_upright.h"
#include "metrics/standard_metrics.h"
#include "engine/sim/step_loop.h"

namespace atlas {
namespace {

Physics physics_of(const EvaluateOptions& o) { return Physics{o.profile, o.contacts, o.platform}; }

}  // namespace

MetricList evaluate_metrics(const EvaluateOptions& o) {
  MetricList metrics;
  metrics.push_back(std::make_unique<StaticMetric>(o.support_tolerance));
  metrics.push_back(std::make_unique<TrdMetric>(o.sim));
  if (o.perturbation) metrics.push_back(std::make_unique<PerturbationMetric>(o.perturbation_settings));
  if (o.dso) metrics.push_back(std::make_unique<DsoMetric>(o.dso_settings));
  return metrics;
}

nlohmann::json to_json(const EvaluateOptions& o) {
  nlohmann::json j = to_json(physics_of(o));
  j.update(TrdMetric(o.sim).parameters());
  j.update(StaticMetric(o.support_tolerance).parameters());
  j["dso"] = o.dso ? DsoMetric(o.dso_settings).parameters() : nlohmann::json(nullptr);
  j["perturbation"] = o.perturbation ? PerturbationMetric(o.perturbation_settings).parameters() : nlohmann::json(nullptr);
  return j;
}

nlohmann::json evaluate_mesh(const MeshItem& item, const EvaluateOptions& o) {
  nlohmann::json r = {{"id", item.id}, {"mesh", item.path}, {"up", item.up}, {"profile", o.profile.name}};
  r["prompt"] = item.prompt.empty() ? nlohmann::json(nullptr) : nlohmann::json(item.prompt);
  r["normalize_extent"] = item.extent > 0 ? nlohmann::json(item.extent) : nlohmann::json(nullptr);
  const MetricList metrics = evaluate_metrics(o);
  // One shape for every record (results/schema/record.schema.json): the keys of every metric evaluate
  // can run, null for a metric not asked for (--no-dso, no --metrics perturbation) or not measured.
  EvaluateOptions every = o;
  every.dso = every.perturbation = true;
  null_record_keys(evaluate_metrics(every), r);
  r["error"] = nullptr;
  r["error_kind"] = nullptr;
  if (!item.error.empty()) {
    r["error"] = item.error;
    r["error_kind"] = "error";
    return r;
  }
  try {
    const Mesh mesh = load_upright(item.path, item.up, o.profile.mass, item.extent);
    fill_record(item.id, mesh, physics_of(o), metrics, r, nullptr, "", item.prompt);
  } catch (const std::exception& e) {
    std::string message = e.what();
    if (message.find(item.path) == std::string::npos) message = item.path + ": " + message;
    r["error"] = message;
    r["error_kind"] = error_kind_of(e);
  }
  return r;
}

}  // namespace atlas
