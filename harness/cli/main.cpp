// atlas-bench: does a generated 3-D model stand? The command-line entry point.
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "harness/cli/argument_checks.h"
#include "harness/cli/clip_command.h"
#include "harness/cli/compare_command.h"
#include "harness/cli/elo_command.h"
#include "harness/cli/evaluate_command.h"
#include "harness/cli/ingest_command.h"
#include "harness/cli/judge_command.h"
#include "harness/cli/fidelity_command.h"
#include "harness/cli/place_command.h"
#include "harness/cli/prompts_command.h"
#include "harness/cli/refine_command.h"
#include "harness/cli/render_command.h"
#include "harness/cli/replay_command.h"
#include "harness/cli/report_command.h"
#include "harness/cli/run_command.h"
#include "harness/cli/tally_command.h"
#include "harness/run/provenance.h"

int main(int argc, char** argv) {
  // Past `ulimit -f` a write fails with EFBIG and its error names the file; the signal would end the
  // process without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"atlas-bench: physical self-support benchmark for text-to-3D meshes (Atlas3D's evaluation)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", atlas::version_line());
  std::vector<std::function<int()>> commands = {
      atlas::add_evaluate_command(app),      atlas::add_place_command(app),  atlas::add_replay_command(app),
      atlas::add_refine_command(app),        atlas::add_run_command(app),    atlas::add_ingest_command(app),
      atlas::add_prompts_command(app),       atlas::add_report_command(app), atlas::add_compare_command(app),
      atlas::add_tally_command(app),         atlas::add_render_command(app), atlas::add_clip_score_command(app),
      atlas::add_clip_tokenize_command(app), atlas::add_judge_command(app),  atlas::add_elo_command(app),
      atlas::add_fidelity_command(app)};
  atlas::require_finite_floats(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  for (auto& run : commands) {
    const int status = run();
    if (status >= 0) return status;
  }
  return 2;
}
