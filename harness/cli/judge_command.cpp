#include "harness/cli/judge_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "engine/parallel/task_pool.h"
#include "harness/cli/exit_status.h"
#include "harness/run/provenance.h"
#include "harness/run/tournament_export.h"
#include "reports/judging/judge_page.h"
#include "reports/judging/judge_plan.h"
#include "reports/judging/judge_run.h"
#include "reports/judging/judgment_exchange.h"
#include "reports/judgments.h"

namespace atlas {

namespace fs = std::filesystem;

std::function<int()> add_judge_command(CLI::App& app) {
  struct Args {
    std::string store, pairs, criteria, command, proxy, name, file, out;
    std::vector<int> views{0, 30, 60, 90};
    bool gpteval3d = false;
    uint64_t seed = 0;
    double timeout = 600;
    int jobs = 0;
    bool quiet = false;
    TournamentSettings tournament;
  };
  auto a = std::make_shared<Args>();
  CLI::App* judge = app.add_subcommand(
      "judge",
      "Pairwise judging as GPTEval3D does it: `plan` pairs methods on each prompt and writes bundles (two objects "
      "side by side from the run's renders), `run` asks a judge (an external command or an automatic proxy), `page` "
      "writes a static page for human judges, `import` / `export` move judgment files; `atlas-bench elo` rates them.");
  judge->require_subcommand(1);

  CLI::App* plan = judge->add_subcommand(
      "plan",
      "Write RUN/judging/plan.json and one bundle (PNG + JSON) per (prompt, pair) from the run's render metric");
  plan->add_option("run", a->store, "results store of `atlas-bench run` (with the render metric)")->required();
  plan->add_option("--pairs", a->pairs, "A:B[,C:D]: each side source/method or method (a method: within each source)")
      ->required();
  plan->add_option("--criteria", a->criteria,
                   "comma-separated criteria (default GPTEval3D's six: text-asset-alignment, 3d-plausibility, "
                   "text-geometry-alignment, texture-details, geometry-details, overall)");
  plan->add_option("--views", a->views, "four views in the 120-view numbering (azimuth 3 v degrees), as a 2 x 2 grid")
      ->delimiter(',')
      ->expected(4)
      ->check(CLI::Range(0, 119))
      ->capture_default_str();
  plan->add_option("--seed", a->seed, "draws which object is shown left")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  plan->add_option("-j,--jobs", a->jobs, "threads (default: all cores)")->check(CLI::Range(0, 4096));

  CLI::App* run = judge->add_subcommand(
      "run",
      "Judge every planned bundle this judge has not judged yet; verdicts go to RUN/judging/judgments.jsonl, "
      "failures (malformed output, timeout, non-zero exit) to judge_errors.jsonl and are tried again next run. "
      "Exit status 0 all judged, 1 some failed, 2 bad arguments.");
  run->add_option("run", a->store, "results store with a judging plan")->required();
  run->add_option("--judge-command", a->command,
                  "shell command of an external judge: bundle JSON on stdin (with image_path), one line "
                  "{\"criterion\": ID, \"winner\": \"left\"|\"right\"|\"tie\"} per criterion on stdout");
  run->add_option("--judge", a->proxy,
                  "an automatic proxy instead: clip (higher CLIP score wins; text-asset alignment only) or physics "
                  "(higher perturbation success at phi_max = 0.02 wins; 3D plausibility only)")
      ->check(CLI::IsMember({"clip", "physics"}));
  run->add_option("--name", a->name, "the judge's name in the records (default command:<program> or proxy:<kind>)");
  run->add_option("--timeout", a->timeout, "seconds an external judge may take per bundle")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e7));
  run->add_option("-j,--jobs", a->jobs, "bundles judged at once (default: all cores)")->check(CLI::Range(0, 4096));

  CLI::App* page = judge->add_subcommand(
      "page",
      "Write RUN/judging/judge.html: a static page for human judges (buttons and keys, progress kept in the "
      "browser, Export writes judgments.jsonl for `judge import`)");
  page->add_option("run", a->store, "results store with a judging plan")->required();

  CLI::App* import = judge->add_subcommand(
      "import",
      "Merge a judgments file (the page's export, another machine's judgments.jsonl, or GPTEval3D's file "
      "with --gpteval3d) into RUN/judging/judgments.jsonl");
  import->add_option("run", a->store, "results store")->required();
  import->add_option("file", a->file, "judgments.jsonl (or GPTEval3D's JSON with --gpteval3d)")->required();
  import->add_flag("--gpteval3d", a->gpteval3d,
                   "FILE is GPTEval3D's judgment file ({criterion: [{m1, m2, result}]}; criterion: index 0-5, "
                   "its config name or our id)");
  import->add_option("--name", a->name, "judge name for GPTEval3D's records (default gpteval3d)");

  CLI::App* exp = judge->add_subcommand("export", "Write RUN's judgments as GPTEval3D's judgment file");
  exp->add_option("run", a->store, "results store")->required();
  exp->add_option(
         "--gpteval3d", a->out,
         "output file ({criterion index: [{m1, m2, result}]}, m1 the left object, as GPTEval3D's code reads it)")
      ->required();
  exp->add_option("--name", a->name, "only this judge's records (default: all)");

  CLI::App* tour = judge->add_subcommand(
      "export-tournament",
      "Write RUN's rows as a GPTEval3D tournament folder (its assets/data_format.md): config.json, prompts.json and "
      "methods/<source>-<method>/<prompt index>/0/rgb_<i>.png and normal_<i>.png, rendered from threestudio's "
      "test cameras (120 views at 512 x 512, azimuths linspace(0, 360, 120)), for GPTEval3D's gpt_eval_alpha.py");
  tour->add_option("run", a->store, "results store of `atlas-bench run`")->required();
  tour->add_option("--out", a->out, "tournament folder to write (must not exist, or be empty)")->required();
  tour->add_option("--views", a->tournament.views, "views per object (GPTEval3D: 120)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600));
  tour->add_option("--size", a->tournament.size, "image side in pixels (GPTEval3D: 512)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8192));
  tour->add_option("--distance", a->tournament.distance,
                   "camera distance from the bounding-box centre, metres (Atlas3D's configs: 2.0; threestudio's default "
                   "1.5)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  tour->add_option("--spp", a->tournament.spp, "samples per pixel")->capture_default_str()->check(CLI::Range(1, 256));
  tour->add_option("-j,--jobs", a->jobs, "threads (default: all cores)")->check(CLI::Range(0, 4096));
  tour->add_flag("-q,--quiet", a->quiet, "no progress lines");

  return [=]() -> int {
    if (!judge->parsed()) return -1;
    if (plan->parsed())
      return exit_status_of("judge plan", [&] {
        set_worker_threads(a->jobs);
        PlanSettings s;
        s.pairs = a->pairs;
        s.criteria = a->criteria;
        s.views = a->views;
        s.seed = a->seed;
        s.tool_version = version_line();
        const Plan p = write_plan(a->store, s);
        for (const std::string& why : p.skipped) std::fprintf(stderr, "judge plan: skipped %s\n", why.c_str());
        std::printf("judge plan: %zu bundles (%zu skipped) in %s\n", p.bundles.size(), p.skipped.size(),
                    (fs::path(a->store) / "judging").c_str());
        if (p.bundles.empty()) throw std::invalid_argument("no bundle could be made (see the skipped pairs above)");
      });
    if (run->parsed()) {
      int status = 0;
      const int bad = exit_status_of("judge run", [&] {
        set_worker_threads(a->jobs);
        JudgeRunSettings s;
        s.command = a->command;
        s.proxy = a->proxy;
        s.name = a->name;
        s.timeout_seconds = a->timeout;
        s.progress = [](int done, int total, const std::string& bundle, const std::string& error) {
          std::fprintf(stderr, "[%d/%d] %s %s%s\n", done, total, bundle.c_str(),
                       error.empty() ? "ok" : "FAILED: ", error.c_str());
        };
        const JudgeRunResult r = run_judge(a->store, s);
        std::printf("judge run: %s: %d bundles, %d judged before, %d judged now, %d failed (tried again next run)\n",
                    r.judge.c_str(), r.bundles, r.already, r.judged, int(r.errors.size()));
        status = r.errors.empty() ? 0 : 1;
      });
      return bad != 0 ? bad : status;
    }
    if (page->parsed())
      return exit_status_of("judge page",
                            [&] { std::printf("judge page: open %s\n", write_judge_page(a->store).c_str()); });
    if (import->parsed())
      return exit_status_of("judge import", [&] {
        std::vector<std::string> rejected;
        try {
          const ImportResult r = import_judgments(a->store, a->file, a->gpteval3d, a->name, &rejected);
          std::printf("judge import: %zu records from %s: %zu added, %zu already there; %s\n", r.read, a->file.c_str(),
                      r.added, r.already, r.into.c_str());
        } catch (const std::invalid_argument&) {
          for (const std::string& why : rejected) std::fprintf(stderr, "judge import: %s\n", why.c_str());
          throw;
        }
      });
    if (tour->parsed())
      return exit_status_of("judge export-tournament", [&] {
        set_worker_threads(a->jobs);
        const TournamentExport r = export_tournament(
            a->store, a->out, a->tournament, [&](size_t done, size_t total, const std::string& row) {
              if (!a->quiet) std::fprintf(stderr, "[%zu/%zu] %s\n", done, total, row.c_str());
            });
        for (const std::string& why : r.skipped) std::fprintf(stderr, "judge export-tournament: skipped %s\n", why.c_str());
        std::printf("judge export-tournament: %zu methods, %zu prompts, %zu objects of %d views to %s\n",
                    r.methods.size(), r.prompts, r.objects, a->tournament.views, a->out.c_str());
      });
    return exit_status_of("judge export", [&] {
      const size_t n = export_gpteval3d(a->store, a->out, a->name);
      std::printf("judge export: %zu judgments to %s\n", n, a->out.c_str());
    });
  };
}

}  // namespace atlas
