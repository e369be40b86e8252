// The suite document, as run/suite.h's load_suite reads it:
//   {"name", "description", "paths_relative_to": "suite",
//    "ingested": {"tool", "sources": [{"label", "folder", "generator", "up", "extent"}], "prompt_map"},
//    "meshes": [{"id", "prompt", "prompt_from": "sidecar" | "prompt map" | "file name",
//                "sources": {label: {"path", "up", "extent"}}}]}
#include "harness/ingest/folder_ingest.h"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <system_error>

#include "engine/io/file_error.h"
#include "engine/io/json_text.h"
#include "engine/io/regular_file.h"
#include "engine/io/text_excerpt.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/up_axis.h"
#include "harness/ingest/generator_axes.h"
#include "harness/ingest/prompt_set.h"
#include "harness/ingest/prompt_slug.h"
#include "harness/ingest/suite_paths.h"
#include "harness/run/suite.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// The mesh formats the loaders read, as lowercase extensions.
const std::set<std::string>& mesh_extensions() {
  static const std::set<std::string> all = {".obj", ".ply", ".off", ".stl", ".glb", ".gltf"};
  return all;
}

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// One source's options filled in: its label, and its up axis from the generator when not given.
FolderSource resolved(FolderSource s) {
  if (s.label.empty()) s.label = fs::path(s.dir).lexically_normal().filename().string();
  if (s.label.empty() || s.label == "." || s.label == "..")
    s.label = fs::absolute(s.dir).lexically_normal().filename().string();
  if (!is_store_name(s.label))
    throw std::invalid_argument("source label '" + s.label + "' (of " + s.dir +
                                ") must be 1-100 letters, digits, '.', '_' or '-' (give --source)");
  if (!s.generator.empty() && s.up.empty()) s.up = generator_axes(s.generator).up;
  if (!s.generator.empty()) generator_axes(s.generator);  // an unknown name is an error either way
  if (s.up.empty()) s.up = "+z";
  parse_orientation(s.up);
  if (!(s.extent >= 0)) throw std::invalid_argument("extent of " + s.dir + " must be at least 0");
  return s;
}

/// The folder's mesh files (by name), hidden ones, sidecars and non-matches left out.
std::vector<fs::path> mesh_files(const FolderSource& s, const std::string& pattern,
                                 std::vector<std::string>& warnings) {
  std::error_code ec;
  if (!fs::is_directory(s.dir, ec)) throw std::runtime_error(s.dir + ": not a folder");
  std::vector<fs::path> out;
  for (fs::directory_iterator it(s.dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::string ext = lowercase(it->path().extension().string());
    if (name.rfind('.', 0) == 0 || ext == ".txt" || !it->is_regular_file(ec)) continue;
    if (pattern.empty() ? !mesh_extensions().count(ext) : fnmatch(pattern.c_str(), name.c_str(), 0) != 0) continue;
    if (!is_valid_utf8(name)) {
      warnings.push_back(valid_utf8(it->path().string()) +
                         ": the file name is not valid UTF-8, so a suite cannot name it exactly; rename it; skipped");
      continue;
    }
    out.push_back(it->path());
  }
  if (ec) throw std::runtime_error(s.dir + ": cannot be listed (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

/// The prompt of `mesh` and where it came from.
std::pair<std::string, std::string> prompt_of(const fs::path& mesh, const FolderIngestOptions& o,
                                              std::vector<std::string>& warnings) {
  const fs::path sidecar = fs::path(mesh).replace_extension(".txt");
  std::error_code ec;
  if (fs::exists(fs::symlink_status(sidecar, ec))) {
    try {
      const std::string text =
          valid_utf8(collapsed_whitespace(read_regular_file(sidecar.string(), kMegabyte, "prompt file")));
      if (!text.empty()) return {text, "sidecar"};
      warnings.push_back(sidecar.string() + ": empty; the prompt is taken from elsewhere");
    } catch (const FileError& e) {
      warnings.push_back(std::string(e.what()) + "; the prompt is taken from elsewhere");
    }
  }
  if (o.prompt_map) {
    for (const std::string& key : {mesh.filename().string(), mesh.stem().string()}) {
      const auto it = o.prompt_map->find(key);
      if (it != o.prompt_map->end() && !collapsed_whitespace(it->second).empty())
        return {collapsed_whitespace(it->second), "prompt map"};
    }
  }
  std::string words = mesh.stem().string();
  std::replace(words.begin(), words.end(), '_', ' ');
  std::replace(words.begin(), words.end(), '-', ' ');
  words = collapsed_whitespace(words);
  return {words.empty() ? mesh.stem().string() : words, "file name"};
}

/// One entry while it is being gathered: its prompt and its file in each source.
struct Gathered {
  std::string prompt, prompt_from;
  std::vector<std::pair<std::string, fs::path>> files;  // (label, file), in the sources' order
};

nlohmann::ordered_json source_record(const FolderSource& s) {
  return {{"label", s.label},
          {"folder", s.dir},
          {"generator", s.generator.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(s.generator)},
          {"up", s.up},
          {"extent", s.extent}};
}

}  // namespace

FolderSuite ingest_folders(const FolderIngestOptions& options) {
  if (options.sources.empty()) throw std::invalid_argument("no folder to ingest");
  std::vector<FolderSource> sources;
  std::set<std::string> labels;
  for (const FolderSource& given : options.sources) {
    sources.push_back(resolved(given));
    if (!labels.insert(sources.back().label).second)
      throw std::invalid_argument("two folders have the source label '" + sources.back().label + "' (give --source)");
  }
  FolderSuite built;
  std::map<std::string, Gathered> by_stem;
  for (const FolderSource& s : sources) {
    std::set<std::string> stems;
    for (const fs::path& file : mesh_files(s, options.pattern, built.warnings)) {
      const std::string stem = file.stem().string();
      if (!stems.insert(stem).second) {
        built.warnings.push_back(file.string() + ": another file of " + s.dir + " has the stem '" + stem +
                                 "'; skipped");
        continue;
      }
      Gathered& g = by_stem[stem];
      const auto [prompt, from] = prompt_of(file, options, built.warnings);
      if (g.files.empty()) {
        g.prompt = prompt;
        g.prompt_from = from;
      } else if (normalized_prompt(prompt) != normalized_prompt(g.prompt) && from != "file name") {
        built.warnings.push_back(file.string() + ": its prompt " + quoted_excerpt(prompt, 60) + " differs from " +
                                 quoted_excerpt(g.prompt, 60) + " (" + g.files.front().first + "'s); kept the first");
      }
      g.files.emplace_back(s.label, file);
      ++built.meshes;
    }
  }
  if (by_stem.empty()) {
    std::string dirs;
    for (const FolderSource& s : sources) dirs += (dirs.empty() ? "" : ", ") + s.dir;
    throw std::runtime_error(
        dirs + ": no mesh files found" +
        (options.pattern.empty() ? " (.obj .ply .off .stl .glb .gltf)" : " matching '" + options.pattern + "'"));
  }
  const fs::path suite_dir = fs::absolute(options.suite_path).parent_path();
  std::set<std::string> ids;
  nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
  for (const auto& [stem, g] : by_stem) {
    nlohmann::ordered_json files = nlohmann::ordered_json::object();
    for (const auto& [label, file] : g.files) {
      const FolderSource& s =
          *std::find_if(sources.begin(), sources.end(), [&](const FolderSource& x) { return x.label == label; });
      files[label] = {{"path", path_relative_to(file, suite_dir)}, {"up", s.up}, {"extent", s.extent}};
    }
    meshes.push_back({{"id", unique_slug(prompt_slug(stem), ids)},
                      {"prompt", g.prompt},
                      {"prompt_from", g.prompt_from},
                      {"sources", files}});
  }
  built.entries = meshes.size();
  nlohmann::ordered_json source_records = nlohmann::ordered_json::array();
  for (const FolderSource& s : sources) source_records.push_back(source_record(s));
  nlohmann::ordered_json& doc = built.suite;
  doc["name"] = options.name.empty() ? fs::path(options.suite_path).stem().string() : options.name;
  doc["description"] = "ingested from mesh folders by atlas-bench ingest folder";
  doc["paths_relative_to"] = "suite";
  doc["ingested"] = {{"tool", "atlas-bench ingest folder"},
                     {"sources", source_records},
                     {"prompt_map", options.prompt_map ? nlohmann::ordered_json(options.prompt_map_path)
                                                       : nlohmann::ordered_json(nullptr)}};
  doc["meshes"] = meshes;
  return built;
}

FolderSuite write_folder_suite(const FolderIngestOptions& options) {
  FolderSuite built = ingest_folders(options);
  write_file_atomic(options.suite_path, json_text(built.suite) + "\n");
  return built;
}

}  // namespace atlas
