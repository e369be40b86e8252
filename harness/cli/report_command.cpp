#include "harness/cli/report_command.h"

#include <cstdio>
#include <memory>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "harness/cli/exit_status.h"
#include "reports/compare_runs.h"
#include "reports/write_report.h"

namespace atlas {

std::function<int()> add_report_command(CLI::App& app) {
  struct Args {
    std::string store, out, summary_out, criterion;
    uint64_t seed = 0;
    int resamples = 1000;
    bool no_figures = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write RUN/report/ from a results store alone: tables.md, tables.tex (booktabs) and tables.csv (Table 1 with "
      "95 % bootstrap intervals over prompts and the paired differences against the baseline, Table 2 success per "
      "phi_max, refinement cost, per-prompt before -> after), figures (SVG and PDF, matplotlib) and index.html.");
  cmd->add_option("run", a->store, "results store of `atlas-bench run`")->required();
  cmd->add_option("--out", a->out, "report folder (default RUN/report)");
  cmd->add_option("--seed", a->seed, "bootstrap seed")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--resamples", a->resamples, "bootstrap resamples")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  cmd->add_option(
      "--criterion", a->criterion,
      "the Elo column's criterion, from RUN/judging/elo.json (`atlas-bench elo`; default: overall, else its first)");
  cmd->add_flag("--no-figures", a->no_figures, "skip the matplotlib figures");
  cmd->add_option(
      "--summary-out", a->summary_out,
      "also write the store's summary (run.json and each row's numbers) to this file: a baseline for compare");
  return when_parsed(cmd, "report", [=] {
    if (a->resamples < 10) throw std::invalid_argument("--resamples must be at least 10");
    ReportSettings s;
    s.out_dir = a->out;
    s.bootstrap.seed = a->seed;
    s.bootstrap.resamples = a->resamples;
    s.elo_criterion = a->criterion;
    if (!a->no_figures) s.figures_command = default_figures_command();
    const ReportFiles files = write_report(a->store, s);
    if (!files.figures_error.empty()) std::fprintf(stderr, "atlas-bench report: %s\n", files.figures_error.c_str());
    if (!a->summary_out.empty())
      write_file_atomic(a->summary_out, json_text(store_summary(read_store(a->store))) + "\n");
    std::fprintf(stderr, "atlas-bench report: wrote %zu files to %s; open %s/index.html\n", files.files.size(),
                 files.out_dir.c_str(), files.out_dir.c_str());
    if (!files.figures_error.empty()) throw std::runtime_error("figures missing: " + files.figures_error);
  });
}

}  // namespace atlas
