#include "harness/cli/evaluate_command.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "engine/parallel/task_pool.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/evaluate_mesh.h"
#include "harness/run/manifest.h"
#include "reports/evaluate_table.h"

namespace atlas {
namespace {

/// What `evaluate` was asked: the run's settings, and which meshes.
struct EvaluateArgs {
  EvaluateRequest request;
  std::vector<std::string> meshes;
  std::string up = "+z";
  std::string json, manifest, corpus_dir;
  double extent = 0;
  bool no_dso = false;
  bool no_dt_fallback = false;
  std::vector<std::string> metrics;
  int jobs = 0;
  bool quiet = false;
};

/// The meshes named on the command line, then those of the manifest.
std::vector<MeshItem> items_of(const EvaluateArgs& a) {
  std::vector<MeshItem> items;
  for (const std::string& path : a.meshes)
    items.push_back(MeshItem{std::filesystem::path(path).stem().string(), path, a.up, "", a.extent, ""});
  if (!a.manifest.empty())
    for (MeshItem& m : load_manifest(a.manifest, a.corpus_dir.empty() ? default_corpus_dir() : a.corpus_dir))
      items.push_back(m);
  if (items.empty()) throw std::invalid_argument("no meshes given (name files or --manifest)");
  return items;
}

int run_evaluate(EvaluateArgs a) {
  int status = 0;
  const int bad = exit_status_of("evaluate", [&] {
    a.request.dso = !a.no_dso;
    a.request.dt_fallback = !a.no_dt_fallback;
    a.request.perturbation = !a.metrics.empty();  // --metrics takes perturbation only
    const EvaluateOptions o = evaluate_options(a.request);
    const std::vector<MeshItem> items = items_of(a);
    const std::string run_name = a.manifest.empty() ? "meshes" : std::filesystem::path(a.manifest).stem().string();
    set_worker_threads(a.jobs);
    const EvaluateRun run = evaluate_meshes(
        items, o, run_name, [&](size_t n, size_t total, const MeshItem& item, const nlohmann::json& record, double s) {
          if (!a.quiet)
            std::fprintf(stderr, "[%zu/%zu] %-24s %s (%.2f s)\n", n, total, item.id.c_str(),
                         record["error"].is_null() ? "ok" : "FAILED", s);
        });
    std::cout << evaluate_table(run.doc);
    const std::string out = a.json.empty() ? "results/evaluate-" + run_name + ".json" : a.json;
    write_file_atomic(out, json_text(run.doc) + "\n");
    std::fprintf(stderr, "evaluated %zu meshes, %zu failed; wrote %s\n", items.size(), run.failed, out.c_str());
    status = run.failed == 0 ? 0 : 1;
  });
  return bad != 0 ? bad : status;
}

}  // namespace

std::function<int()> add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Does each mesh stand? Static stability (support polygon, margin), TRD over a 2 s simulation as "
      "Atlas3D's Warp run computes it, final tilt, and the DSO protocol angle. Prints a table and writes JSON.");
  cmd->add_option("meshes", args->meshes, "mesh files (OBJ, PLY, OFF, STL, GLB/GLTF)");
  cmd->add_option("--up", args->up,
                  "up axis of the named mesh files: +x -x +y -y +z -z, optionally leaning after it, e.g. +y@x:8 (8 "
                  "degrees about +x)")
      ->capture_default_str()
      ->check(up_axis_spec());
  cmd->add_option("--profile", args->request.profile,
                  "physics: atlas3d (the authors' Warp run), atlas3d-paper-params, exact")
      ->capture_default_str()
      ->check(profile_name());
  cmd->add_option(
      "--json", args->json,
      "result file (default results/evaluate-<manifest name, or 'meshes' for named files>.json, relative to the "
      "current directory)");
  cmd->add_option("--manifest", args->manifest,
                  "evaluate every mesh of a corpus manifest, e.g. prompts/figurines.json");
  cmd->add_option("--corpus-dir", args->corpus_dir,
                  "directory manifest paths are relative to (default: the setup cache)");
  cmd->add_option("--contacts", args->request.contacts,
                  "contact candidates: all vertices, hull vertices, or auto (hull on planes)")
      ->capture_default_str()
      ->check(contact_set_name());
  cmd->add_option("--platform", args->request.platform,
                  "what the body stands on for TRD and perturbation: plane, incline:DEG (tilted about y, body turned "
                  "with it), sphere:RADIUS (body on its top; all-vertex contacts)")
      ->capture_default_str()
      ->check(platform_spec());
  cmd->add_option("--dt", args->request.dt,
                  "integration step of TRD and perturbation runs, s, or auto: the largest step stable for each body's "
                  "mass and contacts (default: auto for profile exact, the authors' 0.001 for atlas3d; a run "
                  "flagged integration_unstable at a fixed step runs again at the stable one, see --no-dt-fallback)")
      ->check(step_spec());
  cmd->add_flag("--no-dt-fallback", args->no_dt_fallback,
                  "the stable-step fallback off: a run flagged integration_unstable at a fixed step (the authors' 1 ms) stays flagged, without a verdict, instead of running again at the body's stable step (docs/protocol.md §2.9)");
  cmd->add_option("--T", args->request.T, "simulated time for TRD, s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--density", args->request.density, "density, kg/m^3 (default: the profile's, 1000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--ke", args->request.ke, "contact normal stiffness, N/m (default: the profile's)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--kd", args->request.kd, "contact normal damping, N s/m (default: the profile's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--kf", args->request.kf, "friction stiffness, N s/m (default: the profile's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--mu", args->request.mu, "Coulomb friction coefficient (default: the profile's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--extent", args->extent,
                  "scale the named mesh files so their largest side is this many metres (0: keep the file's units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--support-tol", args->request.support_tolerance, "support polygon band, fraction of the mesh height")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--metrics", args->metrics,
                  "extra metrics beyond static, TRD and DSO: perturbation (success rate per phi_max, paper Table 2)")
      ->delimiter(',')
      ->check(CLI::IsMember({"perturbation"}));
  cmd->add_option("--trials", args->request.trials, "perturbation trials per phi_max")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--seed", args->request.seed, "perturbation seed (draws depend on mesh id, phi_max, trial, seed)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--phi-max", args->request.phi_max, "perturbation phi_max values, rad (default 0,0.01,...,0.12)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-dso", args->no_dso, "skip the 10 s DSO protocol run");
  cmd->add_option("--dso-engine", args->request.dso_engine,
                  "what runs the DSO protocol: mujoco (MuJoCo itself, as DSO runs it; the native angle is recorded "
                  "beside it) or native (our simulator only)")
      ->capture_default_str()
      ->check(dso_engine_name());
  cmd->add_option("--success-rule", args->request.success_rule,
                  "how a perturbation trial is judged: upright-end (top over the last 0.5 s within 3 % of the settled "
                  "upright top), tilted-end (the same window against the tilted start: the paper's words), tilted-all "
                  "(every sample against the tilted start)")
      ->capture_default_str()
      ->check(success_rule_name());
  cmd->add_option("-j,--jobs", args->jobs,
                  "threads shared by meshes and their perturbation trials (default: all cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  return [cmd, args] { return cmd->parsed() ? run_evaluate(*args) : -1; };
}

}  // namespace atlas
