// refine (a mesh through a method, with the command's log) and fidelity (what a change cost the shape).
#include <nanobind/stl/string.h>
#include <string>

#include "engine/mesh/load_upright.h"
#include "harness/run/refine_cost.h"
#include "harness/run/refine_mesh.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/json_arguments.h"
#include "python/mesh_arrays.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {
namespace {

/// An iteration as the progress callback sees it.
nb::dict iteration_dict(const IterationRecord& r) {
  nb::dict d, terms;
  for (const TermValue& t : r.terms) terms[t.name.c_str()] = t.raw;
  d["iteration"] = r.iteration;
  d["attempt"] = r.attempt;
  d["total"] = r.total;
  d["terms"] = terms;
  d["stand_evaluated"] = r.stand_evaluated;
  d["T"] = r.T;
  d["seconds"] = r.seconds;
  return d;
}

}  // namespace

void bind_refine(nb::module_& m) {
  m.def(
      "refine",
      [](nb::handle mesh, const std::string& method, nb::handle config_path, nb::handle config_json,
         const std::string& options, int threads, nb::object progress) {
        const Options o(options);
        const MeshArgument arg = mesh_argument(mesh);
        const std::string path = config_path.is_none() ? "" : os_string(config_path);
        MethodConfig mc;
        if (!config_json.is_none()) {
          mc.values = Options(nb::cast<std::string>(config_json)).raw_object();
          mc.source = "config";
        }
        RefinedMesh out;
        {
          EngineCall call(threads);
          if (!path.empty()) mc = load_method_config(path);
          const PhysicsProfile profile = physics_profile(o.get("profile", std::string("atlas3d")));
          Mesh input = resolve(arg);
          make_upright(input, o.get("up", std::string("+z")), profile.mass, o.get("extent", 0.0));
          out = refine_mesh(input, method, mc, profile, [&](const IterationRecord& r) {
            check_interrupt();
            if (progress.is_none()) return;
            nb::gil_scoped_acquire gil;
            progress(iteration_dict(r));
          });
          out.log["config_file"] = path.empty() ? nlohmann::json(nullptr) : nlohmann::json(path);
          out.log["mesh"] = arg.mesh ? arg.mesh->source : arg.path;
          out.log["up"] = o.get("up", std::string("+z"));
          out.log["extent"] = o.get("extent", 0.0);
        }
        return nb::make_tuple(mesh_dict(out.mesh), json_bytes(out.log));
      },
      "mesh"_a, "method"_a, "config_path"_a.none(), "config_json"_a.none(), "options"_a, "threads"_a,
      "progress"_a.none(),
      "The refined mesh (a dict of arrays, upright frame) and the log `atlas-bench refine` writes, as JSON. The "
      "method's config: a JSON file (config_path), JSON text of a config object (config_json), or neither.");
  m.def(
      "fidelity",
      [](nb::handle before, nb::handle after, const std::string& profile) {
        const MeshArgument a = mesh_argument(before), b = mesh_argument(after);
        nlohmann::json cost;
        {
          EngineCall call(0);
          const PhysicsProfile p = physics_profile(profile);
          cost = refine_cost(resolve(a), resolve(b), p);
        }
        return json_bytes(cost);
      },
      "before"_a, "after"_a, "profile"_a,
      "What changing `before` into `after` cost the shape, as refine's log measures it (Chamfer, Hausdorff, "
      "volume), as JSON.");
}

}  // namespace atlas::python
