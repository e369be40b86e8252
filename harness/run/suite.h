// Benchmark suites (prompts/*.json): prompts, the meshes generated for each, and the run's
// methods, metrics and parameters. A corpus manifest (a "meshes" array of {id, prompt, path, up})
// is a suite whose entries each have the one source "given".
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// One mesh of an entry: which generator made it and where it is.
struct SuiteSource {
  std::string label;  ///< "given" for an entry's "path"; a key of its "sources" otherwise
  std::string path;   ///< resolved file path
  std::string up = "+z";
  double extent = 0;  ///< scale so the largest side is this many metres (0: keep units)
};

/// One prompt of a suite and the meshes generated for it.
struct SuiteEntry {
  std::string id;
  std::string prompt;
  std::vector<SuiteSource> sources;  ///< sorted by label
  std::string kind;   ///< the entry's "kind" (e.g. figure or shape; empty: none), for the report's counts
  std::string error;  ///< set when the entry itself is unusable (no mesh, bad id)
};

/// A whole suite file.
struct Suite {
  std::string name;
  std::string path;                                         ///< the file as given
  std::string sha256;                                       ///< of the file's bytes
  std::vector<std::string> methods;                         ///< empty when the file names none
  std::vector<std::string> metrics;                         ///< empty when the file names none
  nlohmann::json metric_params = nlohmann::json::object();  ///< {metric: {parameter: value}}
  std::string tally;  ///< the "tally" CSV of real-world trials, resolved against the suite's folder; empty: none
  std::vector<SuiteEntry> entries;
};

/// What relative mesh paths of a suite resolve against when the suite does not say.
enum class PathBase {
  kSuiteFolder,  ///< the suite file's folder (`run`)
  kCorpus,       ///< the corpus folder (`evaluate --manifest`, as it always has)
};

/// Reads a suite. Relative mesh paths resolve against `corpus_dir` when the suite says
/// "paths_relative_to": "corpus" (the embedded corpus, extracted by the setup script), against the
/// suite file's folder when it says "suite", and by `base` otherwise. An unusable entry gets
/// `error` set; an unreadable suite throws std::invalid_argument naming the file and the field.
Suite load_suite(const std::string& path, const std::string& corpus_dir, PathBase base = PathBase::kSuiteFolder);

/// Whether `name` can be a folder of the results store: 1-100 characters of [A-Za-z0-9._-], not
/// starting with a dot.
bool is_store_name(const std::string& name);

}  // namespace atlas
