#include "harness/cli/ingest_command.h"

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/cli/argument_checks.h"
#include "harness/cli/exit_status.h"
#include "harness/ingest/folder_ingest.h"
#include "harness/ingest/generator_axes.h"
#include "harness/ingest/prompt_map.h"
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

struct FolderArgs {
  std::vector<std::string> dirs, sources, generators, ups;
  std::vector<double> extents;
  std::string out, pattern, prompts, name;
  bool quiet = false;
};

/// The k-th of `values` given for n folders: none (fallback), one for all, or one per folder.
template <class T>
T per_folder(const std::vector<T>& values, size_t k, size_t n, const char* option, T fallback) {
  if (values.empty()) return fallback;
  if (values.size() == 1) return values[0];
  if (values.size() != n)
    throw std::invalid_argument(std::string(option) + " is given " + std::to_string(values.size()) + " times for " +
                                std::to_string(n) + " folders: give it once (for all) or once per folder");
  return values[k];
}

void run_ingest_folder(const FolderArgs& a) {
  FolderIngestOptions options;
  const size_t n = a.dirs.size();
  if (a.sources.size() == 1 && n > 1)
    throw std::invalid_argument("--source is given once for " + std::to_string(n) + " folders: give one per folder");
  for (size_t k = 0; k < n; ++k) {
    FolderSource s;
    s.dir = a.dirs[k];
    s.label = per_folder(a.sources, k, n, "--source", std::string());
    s.generator = per_folder(a.generators, k, n, "--generator", std::string());
    s.up = per_folder(a.ups, k, n, "--up", std::string());
    s.extent = per_folder(a.extents, k, n, "--extent", 0.0);
    options.sources.push_back(s);
  }
  options.suite_path = a.out;
  options.name = a.name;
  options.pattern = a.pattern;
  if (!a.prompts.empty()) {
    options.prompt_map = load_prompt_map(a.prompts);
    options.prompt_map_path = a.prompts;
  }
  const FolderSuite built = write_folder_suite(options);
  for (const std::string& w : built.warnings) std::cerr << "atlas-bench ingest folder: warning: " << w << "\n";
  if (a.quiet) return;
  std::cerr << "atlas-bench ingest folder: " << built.entries << " prompts, " << built.meshes << " meshes from " << n
            << (n == 1 ? " folder" : " folders") << "; wrote " << a.out << "\n";
}

/// `ingest folder`'s options.
void add_folder_subcommand(CLI::App* ingest, std::function<int()>* run) {
  auto a = std::make_shared<FolderArgs>();
  std::string generators;
  for (const GeneratorAxes& g : known_generators())
    generators += (generators.empty() ? "" : ", ") + g.name + " " + g.up;
  CLI::App* cmd = ingest->add_subcommand(
      "folder",
      "Read folders of mesh files, one file per prompt (any generator's outputs: TRELLIS, Stable Fast 3D, Shap-E, "
      "TripoSR, your own), and write a suite with one source per folder; files of the same stem in different folders "
      "are the same prompt, so methods are compared prompt by prompt. The id is the stem made an id; the prompt is a "
      "sidecar <stem>.txt, else --prompts, else the stem with '_' and '-' as spaces.");
  cmd->add_option("dirs", a->dirs, "folders of meshes (each one source; their files, not subfolders)")->required();
  cmd->add_option("--out", a->out, "suite JSON to write; mesh paths are relative to its folder")->required();
  cmd->add_option("--source", a->sources, "source label of each folder, in order (default: the folder's name)");
  cmd->add_option("--generator", a->generators,
                  "the generator that made a folder's files, which sets --up: " + generators)
      ->check(CLI::IsMember([] {
        std::vector<std::string> names;
        for (const GeneratorAxes& g : known_generators()) names.push_back(g.name);
        return names;
      }()));
  cmd->add_option("--up", a->ups, "up axis of a folder's files (default: the generator's, else +z)")
      ->check(up_axis_spec());
  cmd->add_option("--extent", a->extents,
                  "scale a folder's meshes so the largest side is this many metres (0: keep units)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--pattern", a->pattern, "glob the file names must match, e.g. '*.glb' (default: every mesh format)");
  cmd->add_option("--prompts", a->prompts,
                  "a .json {name: prompt} or a .csv with columns name,prompt (name: file name or stem)");
  cmd->add_option("--name", a->name, "suite name (default: the suite file's stem)");
  cmd->add_flag("-q,--quiet", a->quiet, "no summary line (warnings are still printed)");
  *run = when_parsed(cmd, "ingest folder", [=] { run_ingest_folder(*a); });
}

}  // namespace

std::function<int()> add_ingest_command(CLI::App& app) {
  auto a = std::make_shared<IngestArgs>();
  CLI::App* ingest =
      app.add_subcommand("ingest",
                         "Turn a text-to-3D generator's outputs into a benchmark suite: threestudio's outputs "
                         "folder, or folders of mesh files.");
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
  const std::function<int()> threestudio = when_parsed(cmd, "ingest threestudio", [=] { run_ingest_threestudio(*a); });
  std::function<int()> folder;
  add_folder_subcommand(ingest, &folder);
  return [threestudio, folder] {
    const int status = threestudio();
    return status >= 0 ? status : folder();
  };
}

}  // namespace atlas
