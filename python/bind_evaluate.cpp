// evaluate and replay: the records of `atlas-bench evaluate` and `atlas-bench replay` for one mesh.
#include <algorithm>
#include <nanobind/stl/string.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/mesh/load_upright.h"
#include "harness/run/evaluate_mesh.h"
#include "harness/run/replay_trial.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/json_arguments.h"
#include "python/mesh_arrays.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {
namespace {

const char* const kMetrics[] = {"static", "trd", "perturbation", "dso"};

/// The evaluation `options` ask for: the command's request, then the metrics chosen.
EvaluateOptions evaluate_options_of(const Options& o) {
  EvaluateRequest r;
  r.profile = o.get("profile", r.profile);
  r.contacts = o.get("contacts", r.contacts);
  r.platform = o.get("platform", r.platform);
  r.dt = o.get("dt", r.dt);
  r.dt_fallback = o.get("dt_fallback", r.dt_fallback);
  r.T = o.get("T", r.T);
  r.density = o.get("density", r.density);
  r.ke = o.get("ke", r.ke);
  r.kd = o.get("kd", r.kd);
  r.kf = o.get("kf", r.kf);
  r.mu = o.get("mu", r.mu);
  r.support_tolerance = o.get("support_tol", r.support_tolerance);
  r.dso_engine = o.get("dso_engine", r.dso_engine);
  r.trials = o.get("trials", r.trials);
  r.seed = o.get("seed", r.seed);
  r.phi_max = o.get("phi_max", r.phi_max);
  r.success_rule = o.get("success_rule", r.success_rule);
  const std::vector<std::string> metrics = o.get("metrics", std::vector<std::string>{"static", "trd", "dso"});
  for (const std::string& name : metrics)
    if (std::find(std::begin(kMetrics), std::end(kMetrics), name) == std::end(kMetrics))
      throw std::invalid_argument("metrics: unknown metric '" + name + "' (static, trd, perturbation, dso)");
  auto has = [&](const char* name) { return std::find(metrics.begin(), metrics.end(), name) != metrics.end(); };
  r.dso = has("dso");
  r.perturbation = has("perturbation");
  EvaluateOptions out = evaluate_options(r);
  out.static_stability = has("static");
  out.trd = has("trd");
  return out;
}

/// The record's item: its id, the path or the mesh's source, orientation, scale and prompt.
MeshItem item_of(const Options& o, const MeshArgument& arg) {
  MeshItem item;
  item.path = arg.mesh ? arg.mesh->source : arg.path;
  item.id = o.get("id", std::string("mesh"));
  item.up = o.get("up", item.up);
  item.extent = o.get("extent", 0.0);
  item.prompt = o.get("prompt", std::string());
  return item;
}

}  // namespace

void bind_evaluate(nb::module_& m) {
  m.def(
      "evaluate",
      [](nb::handle mesh, const std::string& options, int threads) {
        const Options o(options);
        const MeshArgument arg = mesh_argument(mesh);
        nlohmann::json record;
        {
          EngineCall call(threads);
          const EvaluateOptions eo = evaluate_options_of(o);
          record = evaluate_loaded(item_of(o, arg), resolve(arg), eo);
        }
        return json_bytes(record);
      },
      "mesh"_a, "options"_a, "threads"_a,
      "The record `atlas-bench evaluate` writes for the mesh (a path or a Mesh), as JSON; options: the "
      "command's, as JSON.");
  m.def(
      "evaluate_parameters",
      [](const std::string& options) { return json_bytes(to_json(evaluate_options_of(Options(options)))); },
      "options"_a, "The run parameters `atlas-bench evaluate` writes into its result file's header, as JSON.");
  m.def(
      "replay",
      [](nb::handle mesh, const std::string& options) {
        const Options o(options);
        ReplayRequest r;
        r.phi_x = o.get("phi_x", r.phi_x);
        r.phi_y = o.get("phi_y", r.phi_y);
        r.T = o.get("T", r.T);
        r.profile = o.get("profile", r.profile);
        r.platform = o.get("platform", r.platform);
        r.success_rule = o.get("success_rule", r.success_rule);
        const MeshArgument arg = mesh_argument(mesh);
        nlohmann::json out;
        {
          EngineCall call(1);
          const ReplaySettings s = replay_settings(r);
          Mesh upright = resolve(arg);
          make_upright(upright, o.get("up", std::string("+z")), s.profile.mass, o.get("extent", 0.0));
          out = to_json(replay_trial(upright, s), s);
        }
        return json_bytes(out);
      },
      "mesh"_a, "options"_a, "One perturbation trial, every sample, as `atlas-bench replay` runs it; as JSON.");
}

}  // namespace atlas::python
