#include "harness/run/evaluate_mesh.h"

#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>

#include "engine/mesh/load_upright.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/no_verdict.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/step_loop.h"
#include "harness/run/provenance.h"
#include "metrics/mujoco_dso.h"
#include "metrics/standard_metrics.h"

namespace atlas {
namespace {

Physics physics_of(const EvaluateOptions& o) { return Physics{o.profile, o.contacts, o.platform}; }

}  // namespace

MetricList evaluate_metrics(const EvaluateOptions& o) {
  MetricList metrics;
  if (o.static_stability) metrics.push_back(std::make_unique<StaticMetric>(o.support_tolerance));
  if (o.trd) metrics.push_back(std::make_unique<TrdMetric>(o.sim));
  if (o.perturbation) metrics.push_back(std::make_unique<PerturbationMetric>(o.perturbation_settings));
  if (o.dso) metrics.push_back(std::make_unique<DsoMetric>(o.dso_settings));
  return metrics;
}

nlohmann::json to_json(const EvaluateOptions& o) {
  nlohmann::json j = to_json(physics_of(o));
  j.update(TrdMetric(o.sim).parameters());
  j.update(StaticMetric(o.support_tolerance).parameters());
  j["dso"] = o.dso ? DsoMetric(o.dso_settings).parameters() : nlohmann::json(nullptr);
  j["perturbation"] =
      o.perturbation ? PerturbationMetric(o.perturbation_settings).parameters() : nlohmann::json(nullptr);
  return j;
}

namespace {

/// The record before any metric: what the item is, and every metric key null. One shape for every
/// record (results/schema/record.schema.json): the keys of every metric evaluate can run, null for
/// a metric not asked for (--no-dso, no --metrics perturbation) or not measured.
nlohmann::json record_head(const MeshItem& item, const EvaluateOptions& o) {
  nlohmann::json r = {{"id", item.id}, {"mesh", item.path}, {"up", item.up}, {"profile", o.profile.name}};
  r["prompt"] = item.prompt.empty() ? nlohmann::json(nullptr) : nlohmann::json(item.prompt);
  r["normalize_extent"] = item.extent > 0 ? nlohmann::json(item.extent) : nlohmann::json(nullptr);
  EvaluateOptions every = o;
  every.static_stability = every.trd = every.dso = every.perturbation = true;
  null_record_keys(evaluate_metrics(every), r);
  r["error"] = nullptr;
  r["error_kind"] = nullptr;
  return r;
}

/// Records failure `e` of `item` in `r`: the message, naming the file, and its kind.
void record_error(const MeshItem& item, const std::exception& e, nlohmann::json& r) {
  std::string message = e.what();
  if (message.find(item.path) == std::string::npos) message = item.path + ": " + message;
  r["error"] = message;
  r["error_kind"] = error_kind_of(e);
}

/// Fills `r` for the upright `mesh`; a run without a verdict is recorded, anything else thrown.
void fill_upright(const MeshItem& item, const Mesh& mesh, const EvaluateOptions& o, nlohmann::json& r) {
  try {
    fill_record(item.id, mesh, physics_of(o), evaluate_metrics(o), r, nullptr, "", item.prompt);
  } catch (const IntegrationUnstable& e) {
    record_error(item, e, r);
  } catch (const ScaleError& e) {
    record_error(item, e, r);
  }
}

}  // namespace

nlohmann::json evaluate_mesh(const MeshItem& item, const EvaluateOptions& o) {
  nlohmann::json r = record_head(item, o);
  if (!item.error.empty()) {
    r["error"] = item.error;
    r["error_kind"] = "error";
    return r;
  }
  try {
    fill_upright(item, load_upright(item.path, item.up, o.profile.mass, item.extent), o, r);
  } catch (const std::exception& e) {
    record_error(item, e, r);
  }
  return r;
}

nlohmann::json evaluate_loaded(const MeshItem& item, const Mesh& mesh, const EvaluateOptions& o) {
  nlohmann::json r = record_head(item, o);
  Mesh upright = mesh;
  make_upright(upright, item.up, o.profile.mass, item.extent);
  fill_upright(item, upright, o, r);
  return r;
}

void check_run_shape(const SimSettings& given) {
  SimSettings settings = given;
  const bool automatic = settings.dt == 0;
  if (automatic) settings.dt = settings.sample_dt;  // auto divides the sample step by construction
  try {
    loop_shape(settings);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const bool dt_fault = !automatic && what.rfind("T =", 0) != 0;
    throw std::invalid_argument(std::string(dt_fault ? "--dt" : "--T") + ": " + what);
  }
}

EvaluateOptions evaluate_options(const EvaluateRequest& r) {
  EvaluateOptions o;
  o.profile = physics_profile(r.profile);
  o.contacts = parse_contact_set(r.contacts);
  o.platform = parse_platform(r.platform);
  if (o.contacts == ContactSet::kHull && !o.platform.hull_contacts_suffice())
    throw std::invalid_argument("--contacts hull is not exact on " + r.platform +
                                " (concave parts of a body can touch a sphere); use auto or all");
  o.profile.stable_step_fallback = r.dt_fallback;
  if (r.density > 0) o.profile.density = r.density;
  if (r.ke >= 0) o.profile.material.ke = r.ke;
  if (r.kd >= 0) o.profile.material.kd = r.kd;
  if (r.kf >= 0) o.profile.material.kf = r.kf;
  if (r.mu >= 0) o.profile.material.mu = r.mu;
  // --dt: the profile's when not given (exact: each body's stable step, else the authors' 1 ms).
  if (r.dt == "auto" || (r.dt.empty() && default_step(o.profile) == 0))
    o.sim.dt = 0;
  else if (!r.dt.empty())
    o.sim.dt = std::stod(r.dt);  // the option's validator read it already
  o.perturbation_settings.sim.dt = o.sim.dt;
  o.sim.T = r.T;
  check_run_shape(o.sim);
  check_run_shape(o.perturbation_settings.sim);
  o.support_tolerance = r.support_tolerance;
  o.dso = r.dso;
  o.dso_settings.engine = parse_dso_engine(r.dso_engine);
  if (o.dso && o.dso_settings.engine == DsoEngine::kMujoco && !mujoco_available())
    throw std::invalid_argument(
        "--dso-engine: this build has no MuJoCo (run scripts/setup.sh, then scripts/build.sh), or "
        "pass native or --no-dso");
  o.perturbation = r.perturbation;
  o.perturbation_settings.rule = parse_success_rule(r.success_rule);
  o.perturbation_settings.trials = r.trials;
  o.perturbation_settings.seed = r.seed;
  if (!r.phi_max.empty()) o.perturbation_settings.phi_max = r.phi_max;
  return o;
}

EvaluateRun evaluate_meshes(const std::vector<MeshItem>& items, const EvaluateOptions& o, const std::string& run_name,
                            const EvaluateProgress& progress) {
  std::vector<nlohmann::json> records(items.size());
  std::mutex lock;
  size_t done = 0;
  parallel_for(items.size(), [&](size_t i) {
    const auto t0 = std::chrono::steady_clock::now();
    records[i] = evaluate_mesh(items[i], o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> guard(lock);
    ++done;
    if (progress) progress(done, items.size(), items[i], records[i], s);
  });
  EvaluateRun run;
  run.doc = provenance("evaluate");
  run.doc.update({{"run", run_name}, {"parameters", to_json(o)}, {"meshes", records}});
  for (const nlohmann::json& r : records) run.failed += r["error"].is_null() ? 0 : 1;
  return run;
}

}  // namespace atlas
