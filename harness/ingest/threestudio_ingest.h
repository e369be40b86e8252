// `ingest threestudio`: a threestudio outputs folder, OUTPUTS/<experiment>/<prompt-slug>@<timestamp>/
// save/it<N>-export/model.obj, turned into a benchmark suite with one entry per prompt and one
// source per experiment.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/ingest/prompt_set.h"

namespace atlas {

/// What to ingest and how to name it.
struct ThreestudioIngestOptions {
  std::string outputs_dir;              ///< threestudio's outputs folder (one folder per experiment)
  std::string suite_path;               ///< where the suite goes; mesh paths are written relative to its folder
  std::string name;                     ///< the suite's name; empty: the outputs folder's name
  std::string up = "+z";                ///< up axis of every mesh (threestudio exports are z-up)
  std::optional<PromptSet> prompt_set;  ///< when set, entries take the ids of its prompts
};

/// One experiment's mesh for a prompt: the latest export of its latest trial.
struct IngestedSource {
  std::string label;        ///< the experiment folder's name
  std::string path;         ///< model.obj, relative to the suite's folder (absolute when no relative path exists)
  std::string export_name;  ///< "it<N>-export"
  std::string trial;        ///< "<prompt-slug>@<timestamp>"
};

/// One prompt of the suite and its meshes, sources sorted by label.
struct IngestedPrompt {
  std::string id;
  std::string prompt;
  std::vector<IngestedSource> sources;
};

/// A suite built from an outputs folder, with what was skipped on the way.
struct ThreestudioSuite {
  std::vector<IngestedPrompt> entries;   ///< sorted by id
  std::vector<std::string> experiments;  ///< labels that gave at least one mesh, sorted
  std::vector<std::string> warnings;     ///< skipped folders (with the reason), prompts not in the set
  nlohmann::ordered_json suite;          ///< the suite document (format in the .cpp's header comment)
};

/// Scans `options.outputs_dir` and builds the suite. Per (experiment, prompt) the trial with the
/// latest timestamp that has an export is used, and in it the highest iteration; prompts are
/// grouped by normalised text. An experiment folder whose name cannot be a suite source label is
/// skipped with a warning. Throws std::invalid_argument for a bad up axis, std::runtime_error when
/// the folder does not exist or yields no mesh at all, or when a matched prompt set id cannot name
/// a suite entry.
ThreestudioSuite ingest_threestudio(const ThreestudioIngestOptions& options);

/// Runs ingest_threestudio and writes the suite to `options.suite_path` (atomically, 2-space JSON
/// with a final newline): the same folder and options give the same bytes.
ThreestudioSuite write_threestudio_suite(const ThreestudioIngestOptions& options);

}  // namespace atlas
