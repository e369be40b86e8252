#include "harness/cli/run_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "engine/io/read_json.h"
#include "engine/parallel/task_pool.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/benchmark_run.h"
#include "harness/run/manifest.h"
#include "harness/run/method_registry.h"
#include "harness/run/run_progress.h"
#include "harness/run/run_request.h"
#include "reports/tally.h"

namespace atlas {
namespace {

struct RunArgs {
  RunRequest request;
  std::string suite, out, corpus_dir;
  int jobs = 0;
  bool quiet = false;
};

int run_run(const RunArgs& a) {
  int status = 0;
  const int bad = exit_status_of("run", [&] {
    const Suite suite = load_suite(a.suite, a.corpus_dir.empty() ? default_corpus_dir() : a.corpus_dir);
    if (!suite.tally.empty()) check_trials_file(suite.tally, suite.path + ": \"tally\"");
    const RunOptions o = run_options(a.request, suite);
    set_worker_threads(a.jobs);
    const std::string out = a.out.empty() ? "results/" + suite.name : a.out;
    RunProgress progress(a.quiet);
    const RunSummary s = run_benchmark(suite, out, o, [&](const RowEvent& e) { progress(e); });
    std::fputs(summary_text(suite, o, s, out).c_str(), stderr);
    status = s.failed == 0 ? 0 : 1;
  });
  return bad != 0 ? bad : status;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run the benchmark: every prompt x source mesh x method of SUITE through the metrics into a results store "
      "(STORE/run.json, STORE/items/<source>/<method>/<id>.json, refined meshes under STORE/meshes/). Rows already in "
      "the store with the same key (mesh bytes, method config, metric parameters, tool version) are not recomputed, so "
      "the same command resumes an interrupted run; --shard K/N takes a deterministic part of the rows. Exit status: 0 "
      "all rows evaluated, 1 some failed (recorded in their items), 2 bad arguments.");
  cmd->add_option("suite", a->suite, "suite file, e.g. prompts/figurines.json (a manifest; entries may carry sources)")
      ->required();
  cmd->add_option("--out", a->out, "results store folder (default results/<suite name>)");
  cmd->add_option("--methods", a->request.methods, "methods to run (default: the suite's, else baseline,atlas3d)")
      ->delimiter(',');
  cmd->add_option("--metrics", a->request.metrics,
                  "metrics: static, trd, perturbation, dso, render, clip (default: the suite's, else the first four)")
      ->delimiter(',');
  cmd->add_option("--config", a->request.configs, "METHOD=FILE: a method's JSON config (repeatable)");
  cmd->add_option("--metric-params", a->request.metric_params,
                  "JSON {metric: {parameter: value}}, inline (e.g. '{\"perturbation\": {\"trials\": 20}}') or a file "
                  "of it; replaces the suite's per metric");
  cmd->add_option("--profile", a->request.profile, "physics: atlas3d, atlas3d-paper-params, exact")
      ->capture_default_str()
      ->check(profile_name());
  cmd->add_option("--platform", a->request.platform, "plane, incline:DEG or sphere:RADIUS")
      ->capture_default_str()
      ->check(platform_spec());
  cmd->add_option("--contacts", a->request.contacts, "contact candidates: auto, all or hull")
      ->capture_default_str()
      ->check(contact_set_name());
  cmd->add_option("--dt", a->request.dt,
                  "integration step of the trd and perturbation metrics, s, or auto (the body's stable step); sets "
                  "trd.dt and perturbation.dt over the suite's parameters (default: auto for profile exact, the "
                  "authors' 0.001 otherwise)")
      ->check(step_spec());
  cmd->add_flag("--no-dt-fallback", a->request.no_dt_fallback,
                "the stable-step fallback off: a run flagged integration_unstable at a fixed step (the authors' 1 ms) stays flagged, without a verdict, instead of running again at the body's stable step (docs/protocol.md §2.9); for the metrics and every method that simulates (atlas3d's L_stand and check, cut-plane)");
  cmd->add_option("--corpus-dir", a->corpus_dir, "where a suite's corpus paths resolve (default: the setup cache)");
  cmd->add_option("--shard", a->request.shard, "take rows k-1, k-1+n, ... of the run (K/N, 1 <= K <= N)")
      ->capture_default_str();
  cmd->add_option("--dso-engine", a->request.dso_engine,
                  "mujoco (default: DSO's protocol in MuJoCo itself, the native angle beside it) or native; sets "
                  "dso.engine over the suite's parameters")
      ->check(dso_engine_name());
  cmd->add_option(
         "--success-rule", a->request.success_rule,
         "how perturbation trials are judged: upright-end (default), tilted-end or tilted-all (docs/commands.md); "
         "sets perturbation.success_rule over the suite's parameters")
      ->check(success_rule_name());
  cmd->add_option("--clip-model", a->request.clip_model,
                  "combined CLIP model (.onnx) for the clip metric (metric_params.clip.model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clip-image-model", a->request.clip_image_model, "CLIP image encoder (.onnx) for the clip metric")
      ->check(CLI::ExistingFile);
  cmd->add_option("--clip-text-model", a->request.clip_text_model, "CLIP text encoder (.onnx) for the clip metric")
      ->check(CLI::ExistingFile);
  cmd->add_option("-j,--jobs", a->jobs, "threads shared by rows, trials and the refinement (default: all cores)")
      ->check(CLI::Range(0, 4096));
  cmd->add_flag("--force", a->request.force,
                "recompute every row, even those the store already holds; in a store of another configuration "
                "(run.json), first remove its items and refined meshes");
  cmd->add_flag(
      "--any-profile", a->request.any_profile,
      "run methods under a profile other than the one they must be judged under (make-it-stand outside exact)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress lines");
  return [cmd, a]() -> int { return cmd->parsed() ? run_run(*a) : -1; };
}

}  // namespace atlas
