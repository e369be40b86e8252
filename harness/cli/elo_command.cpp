#include "harness/cli/elo_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/write_atomic.h"
#include "harness/cli/exit_status.h"
#include "harness/run/provenance.h"
#include "reports/criteria.h"
#include "reports/elo_board.h"
#include "reports/judging/judge_plan.h"
#include "reports/judgments.h"

namespace atlas {

std::function<int()> add_elo_command(CLI::App& app) {
  struct Args {
    std::string store, judgments, criteria, frozen, judge, json;
    std::vector<std::string> anchors;
    int resamples = 1000;
    uint64_t seed = 0;
    std::string gauge = "mean";
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "elo",
      "Elo ratings per criterion from pairwise judgments, as GPTEval3D fits them: the maximum-likelihood Bradley-Terry "
      "model P(i beats j) = 1 / (1 + 10^((e_j - e_i)/400)), a tie a win for both, everyone from 1000, by Newton's "
      "method; 95 % intervals by bootstrap over prompts. With an anchor (GPTEval3D freezes DreamFusion at 1000: "
      "--anchor given/baseline=1000) the ratings are GPTEval3D's; without one ours keep a mean of 1000 while "
      "GPTEval3D's Adam fit drifts, so all its ratings differ from ours by one constant (up to 15 Elo in our tests; "
      "--gauge gpteval3d gives its numbers). "
      "Writes RUN/judging/elo.json (the report's Elo column) and prints one table per criterion.");
  cmd->add_option("run", a->store, "results store with judging/judgments.jsonl (or give --judgments)");
  cmd->add_option("--judgments", a->judgments,
                  "rate this file instead: judgments.jsonl (ours) or .json (GPTEval3D's comparisons, {criterion: [{m1, "
                  "m2, result}]}, "
                  "each criterion keyed by its index 0-5 as GPTEval3D's code writes it, its config.json name '[5] "
                  "Overall', or our id)");
  cmd->add_option("--criteria", a->criteria, "comma-separated criteria to rate (default: every one judged)");
  cmd->add_option("--anchor", a->anchors, "METHOD=ELO held fixed (repeatable), e.g. --anchor given/baseline=1000");
  cmd->add_option("--frozen", a->frozen, "an earlier board (elo.json): its ratings stay fixed while new methods join");
  cmd->add_option("--judge", a->judge,
                  "only this judge's records; 'all' pools every judge (needed when more than one judged)");
  cmd->add_option("--bootstrap", a->resamples, "bootstrap resamples over prompts (0: no interval)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", a->seed, "bootstrap seed")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--gauge", a->gauge,
                  "where ratings with no anchor sit: mean (a mean of 1000) or gpteval3d (where GPTEval3D's own Adam "
                  "fit, lr 0.1 for 10,000 steps from 1000, leaves them: its numbers, drift included)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mean", "gpteval3d"}));
  cmd->add_option("--json", a->json,
                  "also write the board here: {\"criteria\": {C: {\"ratings\": {M: {\"elo\", \"ci\", \"games\"}}}}}");
  return when_parsed(cmd, "elo", [=] {
    namespace fs = std::filesystem;
    if (a->store.empty() == a->judgments.empty())
      throw std::invalid_argument("give a results store or --judgments FILE (one of them)");
    std::vector<Judgment> js;
    const std::string source =
        a->judgments.empty() ? (fs::path(a->store) / "judging" / "judgments.jsonl").string() : a->judgments;
    if (!fs::is_regular_file(source))
      throw std::invalid_argument(source + ": no judgments (run `atlas-bench judge run` or `judge import` first)");
    if (fs::path(source).extension() == ".json") {
      js = from_gpteval3d(read_json_file(source, "GPTEval3D judgment file"), "gpteval3d", source);
    } else {
      const JudgmentsFile f = read_judgments(source);
      for (const std::string& why : f.rejected) std::fprintf(stderr, "atlas-bench elo: skipped %s\n", why.c_str());
      js = f.judgments;
    }
    if (js.empty()) throw std::invalid_argument(source + ": holds no judgments");
    BoardSettings s;
    for (const Criterion& c : a->criteria.empty() ? std::vector<Criterion>{} : parse_criteria(a->criteria))
      s.criteria.push_back(c.id);
    std::set<std::string> judges;
    for (const Judgment& j : js) judges.insert(j.judge);
    if (a->judge.empty() && judges.size() > 1) {
      std::string names;
      for (const std::string& j : judges) names += (names.empty() ? "" : ", ") + j;
      throw std::invalid_argument("judgments from several judges (" + names +
                                  "): rate one with --judge NAME, or pool them with --judge all");
    }
    s.judge = a->judge == "all" ? "" : a->judge;
    if (!s.judge.empty() && !judges.count(s.judge))
      throw std::invalid_argument("--judge: no records by '" + s.judge + "'");
    // The rated judge's judgments of results the store has recomputed since are out of date.
    if (!a->store.empty() && fs::is_regular_file(fs::path(a->store) / "judging" / "plan.json")) {
      std::vector<Judgment> rated;
      for (const Judgment& j : js)
        if (s.judge.empty() || j.judge == s.judge) rated.push_back(j);
      int stale = 0;
      js = current_judgments(rated, read_bundles(a->store), &stale);
      if (stale > 0)
        std::fprintf(stderr,
                     "atlas-bench elo: left out %d judgment(s) of results the store has recomputed since "
                     "(`atlas-bench judge run` judges the new ones)\n",
                     stale);
      if (js.empty())
        throw std::invalid_argument(source + ": every judgment is of results the store has recomputed since");
    }
    for (const std::string& an : a->anchors) {
      const size_t eq = an.rfind('=');
      double v = 0;
      size_t used = 0;
      try {
        v = std::stod(an.substr(eq + 1), &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (eq == std::string::npos || eq == 0 || used == 0 || used != an.size() - eq - 1 || !std::isfinite(v))
        throw std::invalid_argument("--anchor: '" + an + "' is not METHOD=ELO");
      s.anchors[an.substr(0, eq)] = v;
    }
    if (!a->frozen.empty()) {
      s.frozen = read_json_object(a->frozen, "Elo board");
      if (!s.frozen.contains("criteria") || !s.frozen["criteria"].is_object())
        throw std::invalid_argument(a->frozen + ": not an Elo board (no \"criteria\")");
    }
    s.resamples = a->resamples;
    s.seed = a->seed;
    s.gpteval3d_gauge = a->gauge == "gpteval3d";
    nlohmann::json board = elo_board(js, s);
    board["provenance"] = provenance("elo");
    board["judgments"] = a->judgments.empty() ? "judging/judgments.jsonl" : a->judgments;
    std::printf("%s", elo_board_markdown(board).c_str());
    const std::string text = json_text(board) + "\n";
    if (!a->store.empty()) {
      const std::string out = (fs::path(a->store) / "judging" / "elo.json").string();
      write_file_atomic(out, text);
      std::fprintf(stderr, "atlas-bench elo: wrote %s (the report's Elo column)\n", out.c_str());
    }
    if (!a->json.empty()) write_file_atomic(a->json, text);
  });
}

}  // namespace atlas
