#include "harness/cli/refine_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/save_mesh.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/method_registry.h"
#include "harness/run/refine_mesh.h"

namespace atlas {
namespace {

struct RefineArgs {
  std::string mesh, method = "atlas3d", out, config, up = "+z", log, profile = "atlas3d";
  double extent = 0;
  bool quiet = false;
};

/// The default log path: OUT with its extension replaced by ".log.json".
std::string default_log_path(const std::string& out) {
  std::filesystem::path p(out);
  return p.replace_extension(".log.json").string();
}

void run_refine(const RefineArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const MethodConfig config = a.config.empty() ? MethodConfig{} : load_method_config(a.config);
  make_method(a.method)->resolved_config(config);  // bad keys fail here, before the mesh is read
  check_saveable(a.out);
  const PhysicsProfile profile = physics_profile(a.profile);

  const Mesh input = load_upright(a.mesh, a.up, profile.mass, a.extent);
  std::function<void(const IterationRecord&)> progress;
  if (!a.quiet)
    progress = [](const IterationRecord& r) {
      if (!r.stand_evaluated && r.iteration % 10 != 0) return;
      if (r.attempt > 0) std::fprintf(stderr, "restart %d  ", r.attempt);
      std::fprintf(stderr, "iter %5d  total %11.4e ", r.iteration, r.total);
      for (const TermValue& t : r.terms) std::fprintf(stderr, " %s %.3e", t.name.c_str(), t.raw);
      if (r.stand_evaluated) std::fprintf(stderr, "  T %.1f s", r.T);
      std::fprintf(stderr, "  (%.1f s)\n", r.seconds);
    };
  const RefinedMesh refined = refine_mesh(input, a.method, config, profile, progress);
  save_mesh(refined.mesh, a.out);

  nlohmann::json doc = refined.log;
  const nlohmann::json& metrics = doc["metrics"];
  doc.update({{"mesh", a.mesh},
              {"up", a.up},
              {"extent", a.extent},
              {"config_file", a.config.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.config)},
              {"out", a.out},
              {"total_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}});
  const std::string log_path = a.log.empty() ? default_log_path(a.out) : a.log;
  write_file_atomic(log_path, json_text(doc) + "\n");
  if (!a.quiet)
    std::fprintf(
        stderr,
        "%s: %s; %zu iterations, %.1f s; TRD %.4f -> %.4f, Chamfer %.3g %% / Hausdorff %.3g %% of the diagonal; "
        "wrote %s and %s\n",
        a.method.c_str(), doc["stop_reason"].get<std::string>().c_str(), doc["iterations"].size(),
        doc["seconds"].get<double>(), metrics["before"]["trd"].get<double>(), metrics["after"]["trd"].get<double>(),
        100 * metrics["chamfer_fraction_of_diagonal"].get<double>(),
        100 * metrics["hausdorff_fraction_of_diagonal"].get<double>(), a.out.c_str(), log_path.c_str());
}

}  // namespace

std::function<int()> add_refine_command(CLI::App& app) {
  auto a = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand(
      "refine",
      "Make MESH stand with a refinement method (baseline: unchanged; atlas3d: Atlas3D's physical losses in "
      "post-processing mode with a fidelity term). Writes the refined mesh (vertex order, faces and UVs kept) in the "
      "upright frame, as `place` does, and a JSON log of the losses per iteration.");
  cmd->add_option("mesh", a->mesh, "mesh file")->required();
  cmd->add_option("--method", a->method, "baseline, atlas3d, cut-plane or make-it-stand")
      ->capture_default_str()
      ->check(parsed_by("METHOD", [](const std::string& t) { make_method(t); }));
  cmd->add_option("--out", a->out, "refined mesh: .obj, .ply or .glb")->required();
  cmd->add_option("--config", a->config, "JSON config of the method (every key optional; unknown keys are errors)");
  cmd->add_option("--up", a->up, "up axis of the file")->capture_default_str()->check(up_axis_spec());
  cmd->add_option("--extent", a->extent, "scale so the largest side is this many metres (0: keep units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--profile", a->profile, "physics profile of the placement and the before/after metrics")
      ->check(profile_name())
      ->capture_default_str();
  cmd->add_option("--log", a->log, "JSON log (default: OUT with extension .log.json)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress lines");
  return when_parsed(cmd, "refine", [=] { run_refine(*a); });
}

}  // namespace atlas
