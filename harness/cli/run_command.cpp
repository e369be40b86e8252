#include "harness/cli/run_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "engine/io/read_json.h"
#include "engine/parallel/task_pool.h"
#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/run/benchmark_run.h"
#include "harness/run/manifest.h"
#include "harness/run/method_registry.h"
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

std::string duration_text(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return b;
}

// Progress: one line rewritten in place on a terminal, a plain line per finished row otherwise.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(::isatty(2) != 0), t0_(std::chrono::steady_clock::now()) {}

  void operator()(const RowEvent& e) {
    if (quiet_) return;
    const std::string row = e.row->source_label + "/" + e.row->method + "/" + e.row->entry->id;
    if (e.kind == RowEvent::Kind::kComputed || e.kind == RowEvent::Kind::kFailed) computed_ += 1;
    if (e.kind == RowEvent::Kind::kFailed) ++failed_;
    if (e.kind == RowEvent::Kind::kCached) ++cached_;
    if (e.kind == RowEvent::Kind::kStarted) current_ = row;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const size_t left = e.total - e.finished;
    const std::string eta =
        computed_ > 0 ? duration_text(elapsed / static_cast<double>(computed_) * static_cast<double>(left)) : "?";
    if (tty_) {
      std::fprintf(stderr, "\r\033[K[%zu/%zu] %s  cached %zu, failed %zu, ETA %s", e.finished, e.total,
                   current_.c_str(), cached_, failed_, eta.c_str());
      if (e.kind == RowEvent::Kind::kFailed)
        std::fprintf(stderr, "\r\033[KFAILED %s: %s\n", row.c_str(), e.error.c_str());
      if (e.finished == e.total && e.kind != RowEvent::Kind::kStarted) std::fprintf(stderr, "\n");
      return;
    }
    if (e.kind == RowEvent::Kind::kStarted) return;
    const char* what = e.kind == RowEvent::Kind::kCached   ? "cached"
                       : e.kind == RowEvent::Kind::kFailed ? "FAILED"
                                                           : "ok";
    std::fprintf(stderr, "[%zu/%zu] %-40s %s", e.finished, e.total, row.c_str(), what);
    if (e.kind != RowEvent::Kind::kCached) std::fprintf(stderr, " (%.1f s, ETA %s)", e.seconds, eta.c_str());
    if (e.kind == RowEvent::Kind::kFailed) std::fprintf(stderr, ": %s", e.error.c_str());
    std::fprintf(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_;
  size_t computed_ = 0, cached_ = 0, failed_ = 0;
  std::string current_;
};

// A suite's "tally" must read as trials before any row runs, not fail the report afterwards.
void check_tally(const Suite& suite) {
  std::ifstream in(suite.tally, std::ios::binary);
  if (!in) throw std::invalid_argument(suite.path + ": \"tally\": cannot open " + suite.tally);
  std::ostringstream text;
  text << in.rdbuf();
  parse_trials(text.str(), suite.tally);
}

int run_run(const RunArgs& a) {
  int status = 0;
  const int bad = exit_status_of("run", [&] {
    const Suite suite = load_suite(a.suite, a.corpus_dir.empty() ? default_corpus_dir() : a.corpus_dir);
    if (!suite.tally.empty()) check_tally(suite);
    const RunOptions o = run_options(a.request, suite);
    set_worker_threads(a.jobs);
    const std::string out = a.out.empty() ? "results/" + suite.name : a.out;
    Progress progress(a.quiet);
    const RunSummary s = run_benchmark(suite, out, o, [&](const RowEvent& e) { progress(e); });
    std::fprintf(stderr, "run %s: %zu rows", suite.name.c_str(), s.rows);
    if (o.shard.n > 1) std::fprintf(stderr, ", shard %d/%d took %zu", o.shard.k, o.shard.n, s.taken);
    std::fprintf(stderr, ": %zu computed, %zu cached, %zu failed in %s on %d threads; store %s\n", s.computed, s.cached,
                 s.failed, duration_text(s.seconds).c_str(), worker_threads(), out.c_str());
    if (!s.stage_seconds.empty()) {
      std::fprintf(stderr, "time by stage (summed over rows):");
      for (const auto& [stage, t] : s.stage_seconds) std::fprintf(stderr, " %s %.1f s", stage.c_str(), t);
      std::fprintf(stderr, "\n");
    }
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
