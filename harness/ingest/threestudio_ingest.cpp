// The suite document, as run/suite.h's load_suite reads it:
//   {"name", "description", "paths_relative_to": "suite",
//    "ingested": {"tool", "experiments": [labels], "prompt_set": name | null},
//    "meshes": [{"id", "prompt", "up", "sources": {label: {"path", "export", "trial"}}}]}
#include "harness/ingest/threestudio_ingest.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <system_error>

#include "engine/io/json_text.h"
#include "engine/io/text_excerpt.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/up_axis.h"
#include "harness/ingest/prompt_slug.h"
#include "harness/ingest/suite_paths.h"
#include "harness/ingest/threestudio_trial.h"
#include "harness/run/suite.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// The sorted subfolders of `dir`, hidden ones left out.
std::vector<fs::path> subfolders(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory(ec) && it->path().filename().string().rfind('.', 0) != 0) out.push_back(it->path());
  std::sort(out.begin(), out.end());
  return out;
}

/// The experiments' latest trials of one prompt, by label.
struct PromptTrials {
  std::string text;                                // as the first experiment (by label) writes it
  std::map<std::string, ThreestudioTrial> latest;  // label -> trial
};

/// Every usable trial under `outputs`, grouped by normalised prompt; skipped folders go to `warnings`.
std::map<std::string, PromptTrials> collect_trials(const fs::path& outputs, std::vector<std::string>& warnings) {
  std::map<std::string, PromptTrials> by_prompt;
  for (const fs::path& experiment : subfolders(outputs)) {
    const std::string label = experiment.filename().string();
    if (!is_store_name(label)) {
      warnings.push_back(experiment.string() +
                         ": the folder name cannot be a source label (letters, digits, '.', "
                         "'_' or '-'); experiment skipped");
      continue;
    }
    for (const fs::path& dir : subfolders(experiment)) {
      // A suite is UTF-8 text: a name of other bytes could not be written into it as it is.
      if (!is_valid_utf8(dir.filename().string())) {
        warnings.push_back(valid_utf8(dir.string()) +
                           ": the folder name is not valid UTF-8, so a suite cannot name it "
                           "exactly; rename it; skipped");
        continue;
      }
      ThreestudioTrial trial = read_threestudio_trial(dir);
      if (!trial.skip_reason.empty()) {
        warnings.push_back(dir.string() + ": " + trial.skip_reason + "; skipped");
        continue;
      }
      PromptTrials& group = by_prompt[normalized_prompt(trial.prompt)];
      if (group.text.empty()) group.text = trial.prompt;
      const auto it = group.latest.find(label);
      if (it == group.latest.end())
        group.latest.emplace(label, std::move(trial));
      else if (is_later_trial(trial, it->second))
        it->second = std::move(trial);
    }
  }
  return by_prompt;
}

/// The error for an outputs folder without meshes: a hint when it looks like one experiment's
/// folder, else the first reasons trials were skipped (the caller never sees the warnings).
std::runtime_error no_meshes_error(const fs::path& outputs, const std::vector<std::string>& skipped) {
  std::string msg = outputs.string() +
                    ": no threestudio meshes found (expected <experiment>/<prompt>@<timestamp>/"
                    "save/it<N>-export/model.obj)";
  for (const fs::path& sub : subfolders(outputs)) {
    std::error_code ec;
    if (fs::is_regular_file(sub / "configs" / "parsed.yaml", ec))
      return std::runtime_error(msg + "; " + sub.string() +
                                " is itself a trial folder: pass the outputs folder that holds the experiments");
  }
  constexpr size_t kShown = 5;
  if (!skipped.empty()) msg += "; " + std::to_string(skipped.size()) + " trial folder(s) skipped:";
  for (size_t i = 0; i < skipped.size() && i < kShown; ++i) msg += "\n  " + skipped[i];
  if (skipped.size() > kShown) msg += "\n  ... and " + std::to_string(skipped.size() - kShown) + " more";
  return std::runtime_error(msg);
}

/// Gives each prompt its id (the set's, else a unique slug) and turns trials into sources.
std::vector<IngestedPrompt> make_entries(const std::map<std::string, PromptTrials>& by_prompt,
                                         const ThreestudioIngestOptions& options, const fs::path& suite_dir,
                                         std::vector<std::string>& warnings) {
  std::set<std::string> taken;
  if (options.prompt_set)
    for (const SetPrompt& p : options.prompt_set->prompts) taken.insert(p.id);
  std::vector<IngestedPrompt> entries;
  for (const auto& [key, group] : by_prompt) {
    IngestedPrompt entry;
    const SetPrompt* match = options.prompt_set ? find_set_prompt(*options.prompt_set, group.text) : nullptr;
    if (match != nullptr && !is_store_name(match->id))
      throw std::runtime_error(
          options.prompt_set->path + ": id '" + match->id +
          "' cannot name a suite entry (1-100 letters, digits, '.', '_' or '-', not starting with '.')");
    entry.id = match != nullptr ? match->id : unique_slug(prompt_slug(group.text), taken);
    entry.prompt = match != nullptr ? match->prompt : group.text;
    for (const auto& [label, trial] : group.latest)
      entry.sources.push_back({label, path_relative_to(trial.mesh, suite_dir), trial.export_name, trial.folder});
    if (options.prompt_set && match == nullptr) {
      std::string labels;
      for (const IngestedSource& s : entry.sources) labels += (labels.empty() ? "" : ", ") + s.label;
      warnings.push_back("prompt \"" + group.text + "\" (" + labels + ") is not in prompt set '" +
                         options.prompt_set->name + "' (" + options.prompt_set->path + "); ingested as '" + entry.id +
                         "'");
    }
    entries.push_back(std::move(entry));
  }
  std::sort(entries.begin(), entries.end(),
            [](const IngestedPrompt& a, const IngestedPrompt& b) { return a.id < b.id; });
  return entries;
}

/// The suite document of `built`'s entries and experiments.
nlohmann::ordered_json suite_document(const ThreestudioSuite& built, const ThreestudioIngestOptions& options,
                                      const std::string& name) {
  nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
  for (const IngestedPrompt& e : built.entries) {
    nlohmann::ordered_json sources = nlohmann::ordered_json::object();
    for (const IngestedSource& s : e.sources)
      sources[s.label] = {{"path", s.path}, {"export", s.export_name}, {"trial", s.trial}};
    meshes.push_back({{"id", e.id}, {"prompt", e.prompt}, {"up", options.up}, {"sources", sources}});
  }
  nlohmann::ordered_json doc;
  doc["name"] = name;
  doc["description"] = "ingested from a threestudio outputs folder by atlas-bench ingest";
  doc["paths_relative_to"] = "suite";  // so that `evaluate --manifest` does not read them as corpus paths
  doc["ingested"] = {{"tool", "atlas-bench ingest threestudio"},
                     {"experiments", built.experiments},
                     {"prompt_set", options.prompt_set ? nlohmann::ordered_json(options.prompt_set->name)
                                                       : nlohmann::ordered_json(nullptr)}};
  doc["meshes"] = meshes;
  return doc;
}

}  // namespace

ThreestudioSuite ingest_threestudio(const ThreestudioIngestOptions& options) {
  parse_orientation(options.up);  // a bad --up fails before any scanning
  const fs::path outputs(options.outputs_dir);
  std::error_code ec;
  if (!fs::exists(outputs, ec)) throw std::runtime_error(options.outputs_dir + ": no such outputs folder");
  if (!fs::is_directory(outputs, ec)) throw std::runtime_error(options.outputs_dir + ": not a folder");

  ThreestudioSuite built;
  const std::map<std::string, PromptTrials> by_prompt = collect_trials(outputs, built.warnings);
  if (by_prompt.empty()) throw no_meshes_error(outputs, built.warnings);

  const fs::path suite_dir = fs::absolute(options.suite_path).parent_path();
  built.entries = make_entries(by_prompt, options, suite_dir, built.warnings);
  std::set<std::string> labels;
  for (const IngestedPrompt& e : built.entries)
    for (const IngestedSource& s : e.sources) labels.insert(s.label);
  built.experiments.assign(labels.begin(), labels.end());

  // The suite's name names its results store's folder: the outputs folder's name, made one if need be.
  if (!options.name.empty() && !is_store_name(options.name))
    throw std::invalid_argument("--name '" + options.name +
                                "': a suite name must be 1-100 letters, digits, '.', '_' or '-', "
                                "not starting with '.'");
  std::string name =
      !options.name.empty() ? options.name : fs::weakly_canonical(fs::absolute(outputs), ec).filename().string();
  if (!is_store_name(name)) name = prompt_slug(name);
  built.suite = suite_document(built, options, name);
  return built;
}

ThreestudioSuite write_threestudio_suite(const ThreestudioIngestOptions& options) {
  ThreestudioSuite built = ingest_threestudio(options);
  write_file_atomic(options.suite_path, json_text(built.suite) + "\n");
  return built;
}

}  // namespace atlas
