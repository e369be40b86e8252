// `ingest folder`: any generator's output folders (one mesh file per prompt) turned into a suite,
// one source per folder, entries matched across folders by file name, so that methods are
// compared prompt by prompt.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// One folder of meshes and how its files are to be read.
struct FolderSource {
  std::string dir;        ///< the folder (its files, not its subfolders)
  std::string label;      ///< the suite's source label; empty: the folder's name
  std::string generator;  ///< a known generator (generator_axes.h), which sets `up`; empty: none
  std::string up;         ///< the files' up axis; empty: the generator's, else "+z"
  double extent = 0;      ///< scale so the largest side is this many metres (0: keep the units)
};

/// What to ingest and how to name it.
struct FolderIngestOptions {
  std::vector<FolderSource> sources;
  std::string suite_path;  ///< where the suite goes; mesh paths are written relative to its folder
  std::string name;        ///< the suite's name; empty: the suite file's stem
  std::string pattern;     ///< a glob the file names must match (fnmatch); empty: every mesh format
  std::optional<std::map<std::string, std::string>> prompt_map;  ///< name or stem -> prompt (--prompts)
  std::string prompt_map_path;                                   ///< that file, for the suite's record
};

/// A suite built from folders, with what was skipped or chosen on the way.
struct FolderSuite {
  nlohmann::ordered_json suite;       ///< the suite document (format in the .cpp's header comment)
  size_t entries = 0, meshes = 0;     ///< prompts, and mesh files over all sources
  std::vector<std::string> warnings;  ///< files skipped (with the reason), prompts that disagree
};

/// Scans every source's folder and builds the suite. A file's entry is keyed by its stem, the same
/// in every folder; its id is the stem made an id (prompt_slug, made unique); its prompt comes from
/// a sidecar `<stem>.txt` beside it, else the prompt map (by file name, then stem), else the stem
/// with '_' and '-' read as spaces; the first source (in the order given) that has the entry names
/// it. Throws std::invalid_argument for bad options (an unknown generator, a bad up axis, two
/// sources with one label) and std::runtime_error for a folder that cannot be read or when no mesh
/// is found at all.
FolderSuite ingest_folders(const FolderIngestOptions& options);

/// Runs ingest_folders and writes the suite to `options.suite_path` atomically (2-space JSON and a
/// final newline): the same folders and options give the same bytes.
FolderSuite write_folder_suite(const FolderIngestOptions& options);

}  // namespace atlas
