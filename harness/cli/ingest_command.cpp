#include "harness/cli/ingest_command.h"

#include <iostream>
#include <memory>

#include "harness/cli/exit_status.h"
#include "harness/ingest/prompt_set.h"
#include "harness/ingest/threestudio_ingest.h"

namespace atlas {
namespace {

struct IngestArgs {
  std::string outputs_dir, out, prompts, name, up = "+z";
  bool quiet = false;
};

void run_ingest_threestudio(const IngestArgs& a) {
  ThreestudioIngestOptions options;
  options.outputs_dir = a.outputs_dir;
  options.suite_path = a.out;
  options.name = a.name;
  options.up = a.up;
  if (!a.prompts.empty()) options.prompt_set = load_prompt_set(a.prompts);
  const ThreestudioSuite built = write_threestudio_suite(options);
  for (const std::string& w : built.warnings) std::cerr << "atlas-bench ingest threestudio: warning: " << w << "\n";
  if (a.quiet) return;
  size_t meshes = 0;
  for (const IngestedPrompt& e : built.entries) meshes += e.sources.size();
  std::cerr << "atlas-bench ingest threestudio: " << built.entries.size() << " prompts, " << meshes << " meshes from "
            << built.experiments.size() << " experiments; wrote " << a.out << "\n";
}

}  // namespace

std::function<int()> add_ingest_command(CLI::App& app) {
  auto a = std::make_shared<IngestArgs>();
  CLI::App* ingest =
      app.add_subcommand("ingest", "Turn a text-to-3D generator's outputs folder into a benchmark suite.");
  ingest->require_subcommand(1);
  CLI::App* cmd = ingest->add_subcommand(
      "threestudio",
      "Read OUTPUTS_DIR/<experiment>/<prompt-slug>@<timestamp>/save/it<N>-export/model.obj (prompt from "
      "configs/parsed.yaml) and write a suite with one entry per prompt and one source per experiment: per "
      "experiment and prompt, the trial with the latest timestamp (YYYYMMDD-HHMMSS) that has an export, and in it "
      "the highest N. Folders without a config, a prompt or an export are skipped with a warning.");
  cmd->add_option("outputs_dir", a->outputs_dir, "threestudio's outputs folder (one subfolder per experiment)")
      ->required();
  cmd->add_option("--out", a->out, "suite JSON to write; mesh paths are relative to its folder")->required();
  cmd->add_option("--prompts", a->prompts,
                  "prompt set JSON: entries take the ids of its prompts (matched ignoring case and whitespace)");
  cmd->add_option("--name", a->name, "suite name (default: the outputs folder's name)");
  cmd->add_option("--up", a->up, "up axis of the exports")->capture_default_str()->check(up_axis_spec());
  cmd->add_flag("-q,--quiet", a->quiet, "no summary line (warnings are still printed)");
  return when_parsed(cmd, "ingest threestudio", [=] { run_ingest_threestudio(*a); });
}

}  // namespace atlas
