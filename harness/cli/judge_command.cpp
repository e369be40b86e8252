#include "harness/cli/judge_command.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include "harness/cli/exit_status.h"
#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/write_atomic.h"
#include "engine/parallel/task_pool.h"
#include "reports/judging/judge_page.h"
#include "reports/judging/judge_plan.h"
#include "reports/judging/judge_run.h"
#include "reports/judgments.h"
#include "harness/run/provenance.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::vector<int> parse_views(const std::string& list) {
  std::vector<int> out;
  std::stringstream in(list);
  for (std::string v; std::getline(in, v, ',');) {
    size_t used = 0;
    int k = -1;
    try {
      k = std::stoi(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || v.empty()) throw std::invalid_argument("--views: '" + v + "' is not a view number");
    out.push_back(k);
  }
  return out;
}

// Merges `incoming` into STORE/judging/judgments.jsonl: records already there with the same
// verdict on the same pictures (rows) are skipped; prints what happened.
int merge_judgments(const std::string& store, const std::vector<Judgment>& incoming, const std::string& from) {
  const std::string path = (fs::path(store) / "judging" / "judgments.jsonl").string();
  std::map<std::tuple<std::string, std::string, std::string, std::string, std::string>, std::pair<std::string, std::string>> have;
  for (const Judgment& j : read_judgments(path).judgments) have[{j.prompt, j.left, j.right, j.criterion, j.judge}] = {j.winner, j.rows};
  std::vector<Judgment> fresh;
  int same = 0;
  for (const Judgment& j : incoming) {
    const auto it = have.find({j.prompt, j.left, j.right, j.criterion, j.judge});
    if (it != have.end() && it->second == std::make_pair(j.winner, j.rows)) {
      ++same;
      continue;
    }
    fresh.push_back(j);
  }
  if (!fresh.empty()) append_judgments(path, fresh);
  std::printf("judge import: %zu records from %s: %zu added, %d already there; %s\n", incoming.size(), from.c_str(),
              fresh.size(), same, path.c_str());
  return 0;
}

}  // namespace

std::function<int()> add_judge_command(CLI::App& app) {
  struct Args {
    std::string store, pairs, criteria, views = "0,30,60,90", command, proxy, name, file, gpteval3d, out;
    uint64_t seed = 0;
    double timeout = 600;
    int jobs = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* judge = app.add_subcommand(
      "judge",
      "Pairwise judging as GPTEval3D does it: `plan` pairs methods on each prompt and writes bundles (two objects "
      "side by side from the run's renders), `run` asks a judge (an external command or an automatic proxy), `page` "
      "writes a static page for human judges, `import` / `export` move judgment files; `atlas-bench elo` rates them.");
  judge->require_subcommand(1);

  CLI::App* plan = judge->add_subcommand(
      "plan", "Write RUN/judging/plan.json and one bundle (PNG + JSON) per (prompt, pair) from the run's render metric");
  plan->add_option("run", a->store, "results store of `atlas-bench run` (with the render metric)")->required();
  plan->add_option("--pairs", a->pairs, "A:B[,C:D]: each side source/method or method (a method: within each source)")->required();
  plan->add_option("--criteria", a->criteria,
                   "comma-separated criteria (default GPTEval3D's six: text-asset-alignment, 3d-plausibility, "
                   "text-geometry-alignment, texture-details, geometry-details, overall)");
  plan->add_option("--views", a->views, "four views in the 120-view numbering (azimuth 3 v degrees), as a 2 x 2 grid")
      ->capture_default_str();
  plan->add_option("--seed", a->seed, "draws which object is shown left")->capture_default_str()->check(CLI::NonNegativeNumber);
  plan->add_option("-j,--jobs", a->jobs, "threads (default: all cores)")->check(CLI::Range(0, 4096));

  CLI::App* run = judge->add_subcommand(
      "run", "Judge every planned bundle this judge has not judged yet; verdicts go to RUN/judging/judgments.jsonl, "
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
  run->add_option("--timeout", a->timeout, "seconds an external judge may take per bundle")->capture_default_str()
      ->check(CLI::Range(0.001, 1e7));
  run->add_option("-j,--jobs", a->jobs, "bundles judged at once (default: all cores)")->check(CLI::Range(0, 4096));

  CLI::App* page = judge->add_subcommand(
      "page", "Write RUN/judging/judge.html: a static page for human judges (buttons and keys, progress kept in the "
              "browser, Export writes judgments.jsonl for `judge import`)");
  page->add_option("run", a->store, "results store with a judging plan")->required();

  CLI::App* import = judge->add_subcommand(
      "import", "Merge a judgments file (the page's export, another machine's judgments.jsonl, or GPTEval3D's file "
                "with --gpteval3d) into RUN/judging/judgments.jsonl");
  import->add_option("run", a->store, "results store")->required();
  import->add_option("file", a->file, "judgments.jsonl (or GPTEval3D's JSON with --gpteval3d)")->required();
  import->add_flag_function("--gpteval3d", [a](int64_t) { a->gpteval3d = "yes"; },
                            "FILE is GPTEval3D's judgment file ({criterion: [{m1, m2, result}]})");
  import->add_option("--name", a->name, "judge name for GPTEval3D's records (default gpteval3d)");

  CLI::App* exp = judge->add_subcommand("export", "Write RUN's judgments as GPTEval3D's judgment file");
  exp->add_option("run", a->store, "results store")->required();
  exp->add_option("--gpteval3d", a->out, "output file ({criterion: [{m1, m2, result}]}, m1 the left object)")->required();
  exp->add_option("--name", a->name, "only this judge's records (default: all)");

  return [=]() -> int {
    if (!judge->parsed()) return -1;
    if (plan->parsed())
      return exit_status_of("judge plan", [&] {
        set_worker_threads(a->jobs);
        PlanSettings s;
        s.pairs = a->pairs;
        s.criteria = a->criteria;
        s.views = parse_views(a->views);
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
          std::fprintf(stderr, "[%d/%d] %s %s%s\n", done, total, bundle.c_str(), error.empty() ? "ok" : "FAILED: ",
                       error.c_str());
        };
        const JudgeRunResult r = run_judge(a->store, s);
        std::printf("judge run: %s: %d bundles, %d judged before, %d judged now, %d failed (tried again next run)\n",
                    r.judge.c_str(), r.bundles, r.already, r.judged, int(r.errors.size()));
        status = r.errors.empty() ? 0 : 1;
      });
      return bad != 0 ? bad : status;
    }
    if (page->parsed())
      return exit_status_of("judge page", [&] { std::printf("judge page: open %s\n", write_judge_page(a->store).c_str()); });
    if (import->parsed())
      return exit_status_of("judge import", [&] {
        if (!fs::is_directory(fs::path(a->store) / "judging") && !fs::is_regular_file(fs::path(a->store) / "run.json"))
          throw std::invalid_argument(a->store + ": not a results store (no run.json)");
        if (!fs::is_regular_file(a->file)) throw std::invalid_argument(a->file + ": cannot open");
        std::vector<Judgment> incoming;
        if (!a->gpteval3d.empty()) {
          incoming = from_gpteval3d(read_json_file(a->file, "GPTEval3D judgment file"), a->name.empty() ? "gpteval3d" : a->name, a->file);
        } else {
          const JudgmentsFile f = read_judgments(a->file);
          if (!f.rejected.empty()) {
            for (const std::string& why : f.rejected) std::fprintf(stderr, "judge import: %s\n", why.c_str());
            throw std::invalid_argument(a->file + ": " + std::to_string(f.rejected.size()) +
                                        " lines are not judgment records; nothing imported");
          }
          incoming = f.judgments;
        }
        merge_judgments(a->store, incoming, a->file);
      });
    return exit_status_of("judge export", [&] {
      const JudgmentsFile f = read_judgments((fs::path(a->store) / "judging" / "judgments.jsonl").string());
      std::vector<Judgment> js;
      for (const Judgment& j : f.judgments)
        if (a->name.empty() || j.judge == a->name) js.push_back(j);
      if (js.empty()) throw std::invalid_argument(a->store + ": no judgments to export");
      write_file_atomic(a->out, json_text(to_gpteval3d(js)) + "\n");
      std::printf("judge export: %zu judgments to %s\n", js.size(), a->out.c_str());
    });
  };
}

}  // namespace atlas
