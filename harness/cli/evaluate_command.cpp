#include "harness/cli/evaluate_command.h"

#include "engine/io/json_text.h"
#include "metrics/mujoco_dso.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "harness/cli/argument_checks.h"
#include "engine/parallel/task_pool.h"
#include "harness/run/provenance.h"
#include "reports/evaluate_table.h"
#include "harness/run/evaluate_mesh.h"
#include "harness/run/manifest.h"
#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

struct EvaluateArgs {
  std::vector<std::string> meshes;
  std::string up = "+z";
  std::string profile = "atlas3d";
  std::string json;
  std::string manifest;
  std::string corpus_dir;
  std::string contacts = "auto";
  std::string platform = "plane";
  std::string dt;  // empty: the profile's (exact: auto, else 1 ms)
  double T = 2.0;
  double density = 0;
  double ke = -1, kd = -1, kf = -1, mu = -1;
  double support_tol = 0.005;
  double extent = 0;
  bool no_dso = false;
  std::vector<std::string> metrics;
  int trials = 100;
  uint64_t seed = 0;
  std::vector<double> phi_max;
  std::string success_rule = "upright-end";
  std::string dso_engine = "mujoco";
  int jobs = 0;
  bool quiet = false;
};

int run_evaluate(const EvaluateArgs& a) {
  EvaluateOptions o;
  try {
    o.profile = parse_option("--profile", [&] { return physics_profile(a.profile); });
    o.contacts = parse_option("--contacts", [&] { return parse_contact_set(a.contacts); });
    o.platform = parse_option("--platform", [&] { return parse_platform(a.platform); });
    if (o.contacts == ContactSet::kHull && !o.platform.hull_contacts_suffice())
      throw std::invalid_argument("--contacts hull is not exact on " + a.platform +
                                  " (concave parts of a body can touch a sphere); use auto or all");
  } catch (const std::invalid_argument& e) {
    std::cerr << "atlas-bench evaluate: " << e.what() << "\n";
    return 2;
  }
  if (a.density > 0) o.profile.density = a.density;
  if (a.ke >= 0) o.profile.material.ke = a.ke;
  if (a.kd >= 0) o.profile.material.kd = a.kd;
  if (a.kf >= 0) o.profile.material.kf = a.kf;
  if (a.mu >= 0) o.profile.material.mu = a.mu;
  try {
    if (a.dt == "auto" || (a.dt.empty() && o.profile.mass == MassConvention::kExact)) {
      o.sim.dt = 0;
    } else if (!a.dt.empty()) {
      size_t used = 0;
      o.sim.dt = std::stod(a.dt, &used);
      if (used != a.dt.size() || !(o.sim.dt > 0)) throw std::invalid_argument("bad");
    }
  } catch (const std::exception&) {
    std::cerr << "atlas-bench evaluate: --dt: expected a positive number of seconds or auto, got '" << a.dt << "'\n";
    return 2;
  }
  o.perturbation_settings.sim.dt = o.sim.dt;
  o.sim.T = a.T;
  // Every value is checked before the first mesh is read: a bad one is exit 2, not a failed record per mesh.
  try {
    check_up_option("--up", a.up);
    check_run_shape(o.sim);
    check_run_shape(o.perturbation_settings.sim);
    for (const double phi : a.phi_max) {
      if (phi < 0) throw std::invalid_argument("--phi-max: " + std::to_string(phi) + " rad is negative");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "atlas-bench evaluate: " << e.what() << "\n";
    return 2;
  }
  o.support_tolerance = a.support_tol;
  o.dso = !a.no_dso;
  for (const std::string& m : a.metrics) {
    if (m == "perturbation") {
      o.perturbation = true;
    } else {
      std::cerr << "atlas-bench evaluate: --metrics: unknown metric '" << m << "' (known: perturbation)\n";
      return 2;
    }
  }
  try {
    o.dso_settings.engine = parse_dso_engine(a.dso_engine);
    if (o.dso && o.dso_settings.engine == DsoEngine::kMujoco && !mujoco_available())
      throw std::invalid_argument("this build has no MuJoCo (run scripts/setup.sh, then scripts/build.sh), or pass "
                                  "native or --no-dso");
  } catch (const std::invalid_argument& e) {
    std::cerr << "atlas-bench evaluate: --dso-engine: " << e.what() << "\n";
    return 2;
  }
  try {
    o.perturbation_settings.rule = parse_success_rule(a.success_rule);
  } catch (const std::invalid_argument& e) {
    std::cerr << "atlas-bench evaluate: --success-rule: " << e.what() << "\n";
    return 2;
  }
  o.perturbation_settings.trials = a.trials;
  o.perturbation_settings.seed = a.seed;
  if (!a.phi_max.empty()) o.perturbation_settings.phi_max = a.phi_max;
  if (a.trials < 1) {
    std::cerr << "atlas-bench evaluate: --trials must be at least 1\n";
    return 2;
  }

  std::vector<MeshItem> items;
  for (const std::string& path : a.meshes)
    items.push_back(MeshItem{std::filesystem::path(path).stem().string(), path, a.up, "", a.extent, ""});
  std::string run_name = "meshes";
  if (!a.manifest.empty()) {
    try {
      const std::string dir = a.corpus_dir.empty() ? default_corpus_dir() : a.corpus_dir;
      for (MeshItem& m : load_manifest(a.manifest, dir)) items.push_back(m);
    } catch (const std::exception& e) {
      std::cerr << "atlas-bench evaluate: " << e.what() << "\n";
      return 2;
    }
    run_name = std::filesystem::path(a.manifest).stem().string();
  }
  if (items.empty()) {
    std::cerr << "atlas-bench evaluate: no meshes given (name files or --manifest)\n";
    return 2;
  }

  std::vector<nlohmann::json> records(items.size());
  std::atomic<size_t> done{0};
  std::mutex print;
  set_worker_threads(a.jobs);
  parallel_for(items.size(), [&](size_t i) {
    const auto t0 = std::chrono::steady_clock::now();
    records[i] = evaluate_mesh(items[i], o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const size_t n = ++done;
    if (!a.quiet) {
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "[%zu/%zu] %-24s %s (%.2f s)\n", n, items.size(), items[i].id.c_str(),
                   records[i]["error"].is_null() ? "ok" : "FAILED", s);
    }
  });

  nlohmann::json doc = provenance("evaluate");
  doc.update({{"run", run_name}, {"parameters", to_json(o)}, {"meshes", records}});
  std::cout << evaluate_table(doc);
  const std::string out = a.json.empty() ? "results/evaluate-" + run_name + ".json" : a.json;
  try {
    write_file_atomic(out, json_text(doc) + "\n");
  } catch (const std::runtime_error& e) {
    std::cerr << "atlas-bench evaluate: " << e.what() << "\n";
    return 1;
  }
  size_t failed = 0;
  for (const auto& r : records) failed += r["error"].is_null() ? 0 : 1;
  std::fprintf(stderr, "evaluated %zu meshes, %zu failed; wrote %s\n", records.size(), failed, out.c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Does each mesh stand? Static stability (support polygon, margin), TRD over a 2 s simulation as "
      "Atlas3D's Warp run computes it, final tilt, and the DSO protocol angle. Prints a table and writes JSON.");
  cmd->add_option("meshes", args->meshes, "mesh files (OBJ, PLY, OFF, STL, GLB/GLTF)");
  cmd->add_option("--up", args->up, "up axis of the named mesh files: +x -x +y -y +z -z, optionally leaning after it, e.g. +y@x:8 (8 degrees about +x)")->capture_default_str();
  cmd->add_option("--profile", args->profile, "physics: atlas3d (the authors' Warp run), atlas3d-paper-params, exact")
      ->capture_default_str();
  cmd->add_option("--json", args->json, "result file (default results/evaluate-<manifest name, or 'meshes' for named files>.json, relative to the "
                  "current directory)");
  cmd->add_option("--manifest", args->manifest, "evaluate every mesh of a corpus manifest, e.g. prompts/figurines.json");
  cmd->add_option("--corpus-dir", args->corpus_dir, "directory manifest paths are relative to (default: the setup cache)");
  cmd->add_option("--contacts", args->contacts, "contact candidates: all vertices, hull vertices, or auto (hull on planes)")
      ->capture_default_str();
  cmd->add_option("--platform", args->platform,
                  "what the body stands on for TRD and perturbation: plane, incline:DEG (tilted about y, body turned "
                  "with it), sphere:RADIUS (body on its top; all-vertex contacts)")
      ->capture_default_str();
  cmd->add_option("--dt", args->dt,
                  "integration step of TRD and perturbation runs, s, or auto: the largest step stable for each body's "
                  "mass and contacts (default: auto for profile exact, the authors' 0.001 for atlas3d)");
  cmd->add_option("--T", args->T, "simulated time for TRD, s")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--density", args->density, "density, kg/m^3 (default: the profile's, 1000)")->check(CLI::PositiveNumber);
  cmd->add_option("--ke", args->ke, "contact normal stiffness, N/m (default: the profile's)")->check(CLI::PositiveNumber);
  cmd->add_option("--kd", args->kd, "contact normal damping, N s/m (default: the profile's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--kf", args->kf, "friction stiffness, N s/m (default: the profile's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--mu", args->mu, "Coulomb friction coefficient (default: the profile's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--extent", args->extent,
                  "scale the named mesh files so their largest side is this many metres (0: keep the file's units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--support-tol", args->support_tol, "support polygon band, fraction of the mesh height")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--metrics", args->metrics,
                  "extra metrics beyond static, TRD and DSO: perturbation (success rate per phi_max, paper Table 2)")
      ->delimiter(',');
  cmd->add_option("--trials", args->trials, "perturbation trials per phi_max")->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--seed", args->seed, "perturbation seed (draws depend on mesh id, phi_max, trial, seed)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--phi-max", args->phi_max, "perturbation phi_max values, rad (default 0,0.01,...,0.12)")
      ->delimiter(',');
  cmd->add_flag("--no-dso", args->no_dso, "skip the 10 s DSO protocol run");
  cmd->add_option("--dso-engine", args->dso_engine,
                  "what runs the DSO protocol: mujoco (MuJoCo itself, as DSO runs it; the native angle is recorded "
                  "beside it) or native (our simulator only)")
      ->capture_default_str();
  cmd->add_option("--success-rule", args->success_rule,
                  "how a perturbation trial is judged: upright-end (top over the last 0.5 s within 3 % of the settled "
                  "upright top), tilted-end (the same window against the tilted start: the paper's words), tilted-all "
                  "(every sample against the tilted start)")
      ->capture_default_str();
  cmd->add_option("-j,--jobs", args->jobs, "threads shared by meshes and their perturbation trials (default: all cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  return [cmd, args] { return cmd->parsed() ? run_evaluate(*args) : -1; };
}

}  // namespace atlas
