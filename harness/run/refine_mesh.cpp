#include "harness/run/refine_mesh.h"

#include <chrono>
#include <memory>

#include "harness/run/method_registry.h"
#include "harness/run/provenance.h"
#include "harness/run/refine_cost.h"

namespace atlas {

RefinedMesh refine_mesh(const Mesh& upright, const std::string& method_name, const MethodConfig& config,
                        const PhysicsProfile& profile,
                        const std::function<void(const IterationRecord&)>& on_iteration) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<Method> method = make_method(method_name);
  const nlohmann::json used = method->resolved_config(config);  // bad keys fail here, before any work
  RefineLog log;
  log.on_iteration = on_iteration;
  RefinedMesh out;
  out.mesh = method->refine(upright, config, &log);
  nlohmann::json metrics = {{"before", stand_summary(upright, profile)}, {"after", stand_summary(out.mesh, profile)}};
  metrics.update(refine_cost(upright, out.mesh, profile));
  out.log = to_json(log);
  out.log["config"] = used;
  out.log.update(provenance("refine"));
  out.log.update({{"profile", profile.name},
                  {"frame", "upright: z up, lowest input vertex on z = 0, input centre of mass over the origin"},
                  {"vertices", out.mesh.V.rows()},
                  {"faces", out.mesh.F.rows()},
                  {"metrics", metrics},
                  {"total_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}});
  return out;
}

}  // namespace atlas
