#include "harness/run/suite.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "engine/io/file_error.h"
#include "engine/io/json_text.h"
#include "engine/io/regular_file.h"
#include "engine/io/sha256.h"
#include "engine/io/text_excerpt.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// A suite of a hundred thousand entries takes about 20 MB; a file past this is not a suite.
constexpr uintmax_t kLargestSuite = 64 * kMegabyte;

std::vector<std::string> string_list(const nlohmann::json& doc, const char* key, const std::string& where) {
  std::vector<std::string> out;
  if (!doc.contains(key)) return out;
  const nlohmann::json& v = doc[key];
  if (!v.is_array()) throw std::invalid_argument(where + ": \"" + key + "\" must be an array of names");
  for (const auto& x : v) {
    if (!x.is_string())
      throw std::invalid_argument(where + ": \"" + key + "\" must hold names (strings), got " + json_text(x, -1));
    out.push_back(x.get<std::string>());
  }
  return out;
}

std::string resolve(const std::string& file, const fs::path& base) {
  const fs::path p(file);
  return p.is_absolute() ? p.string() : (base / p).lexically_normal().string();
}

// One source value: a path string, or {path, up?, extent?}. Throws a message for the entry.
SuiteSource source_of(const std::string& label, const nlohmann::json& v, const std::string& up, double extent,
                      const fs::path& base) {
  SuiteSource s{label, "", up, extent};
  if (v.is_string()) {
    s.path = resolve(v.get<std::string>(), base);
    return s;
  }
  if (!v.is_object() || !v.contains("path") || !v["path"].is_string())
    throw std::runtime_error("source '" + label + "' must be a path or an object with a string \"path\"");
  s.path = resolve(v["path"].get<std::string>(), base);
  if (v.contains("up")) {
    if (!v["up"].is_string())
      throw std::runtime_error("source '" + label + "': \"up\" must be a string such as \"+z\"");
    s.up = v["up"];
  }
  if (v.contains("extent")) {
    if (!v["extent"].is_number() || v["extent"].get<double>() < 0)
      throw std::runtime_error("source '" + label + "': \"extent\" must be a non-negative number of metres");
    s.extent = v["extent"];
  }
  return s;
}

}  // namespace

bool is_store_name(const std::string& name) {
  if (name.empty() || name.size() > 100 || name[0] == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

Suite load_suite(const std::string& path, const std::string& corpus_dir, PathBase default_base) {
  std::string bytes;
  try {
    bytes = read_regular_file(path, kLargestSuite, "suite file");
  } catch (const FileError& e) {
    throw std::invalid_argument(path + ": cannot read the suite: " + e.problem());
  }
  Suite suite;
  suite.path = path;
  suite.sha256 = sha256_hex(bytes);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number past double (1e400)
    throw std::invalid_argument(path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("meshes") || !doc["meshes"].is_array())
    throw std::invalid_argument(path + ": expected an object with a \"meshes\" array");
  suite.name = fs::path(path).stem().string();
  if (doc.contains("name")) {
    // The name is the store's folder under results/: it must be one folder name, not a path.
    if (!doc["name"].is_string() || !is_store_name(doc["name"].get<std::string>()))
      throw std::invalid_argument(
          path + ": \"name\" " + quoted_excerpt(json_text(doc["name"], -1), 40) +
          " must be 1-100 characters of letters, digits, '.', '_' or '-', not starting with '.' "
          "(it names the results store's folder)");
    suite.name = doc["name"];
  }
  suite.methods = string_list(doc, "methods", path);
  suite.metrics = string_list(doc, "metrics", path);
  if (doc.contains("metric_params")) {
    if (!doc["metric_params"].is_object())
      throw std::invalid_argument(path + ": \"metric_params\" must be an object {metric: {parameter: value}}");
    suite.metric_params = doc["metric_params"];
  }
  if (doc.contains("tally")) {
    if (!doc["tally"].is_string() || doc["tally"].get<std::string>().empty())
      throw std::invalid_argument(path + ": \"tally\" must be the path of a CSV of real-world trials");
    // Like the suite's meshes by default: a relative path is beside the suite file.
    suite.tally = resolve(doc["tally"].get<std::string>(), fs::path(path).parent_path());
  }
  double extent = 0;
  if (doc.contains("normalize_extent")) {
    if (!doc["normalize_extent"].is_number() || doc["normalize_extent"].get<double>() < 0)
      throw std::invalid_argument(path + ": \"normalize_extent\" must be a non-negative number of metres");
    extent = doc["normalize_extent"].get<double>();
  }
  fs::path base = default_base == PathBase::kCorpus ? fs::path(corpus_dir) : fs::path(path).parent_path();
  if (doc.contains("paths_relative_to")) {
    if (doc["paths_relative_to"] != "corpus" && doc["paths_relative_to"] != "suite")
      throw std::invalid_argument(path + ": \"paths_relative_to\" must be \"corpus\" or \"suite\"");
    base = doc["paths_relative_to"] == "corpus" ? fs::path(corpus_dir) : fs::path(path).parent_path();
  }

  // Every id the file gives, so that an unusable entry's placeholder name can never be one of them.
  std::set<std::string> given;
  for (const auto& e : doc["meshes"])
    if (e.is_object() && e.contains("id") && e["id"].is_string()) given.insert(e["id"].get<std::string>());
  std::set<std::string> ids;
  int index = 0;
  for (const auto& e : doc["meshes"]) {
    SuiteEntry entry;
    entry.id = "entry-" + std::to_string(index++);
    for (int k = 2; given.count(entry.id) != 0; ++k)
      entry.id = "entry-" + std::to_string(index - 1) + "-" + std::to_string(k);
    try {
      if (!e.is_object()) throw std::runtime_error("is not an object");
      // An id that cannot name a file, or that an earlier entry took, leaves the entry-N name.
      if (e.contains("id")) {
        if (!e["id"].is_string()) throw std::runtime_error("\"id\" must be a string");
        const std::string id = e["id"];
        if (!is_store_name(id))
          throw std::runtime_error(
              "id '" + id + "' must be 1-100 characters of letters, digits, '.', '_' or '-', not starting with '.'");
        if (ids.count(id)) throw std::runtime_error("id '" + id + "' is used by an earlier entry");
        entry.id = id;
      }
      ids.insert(entry.id);
      if (e.contains("prompt") && e["prompt"].is_string()) entry.prompt = e["prompt"];
      if (e.contains("kind")) {
        if (!e["kind"].is_string() || e["kind"].get<std::string>().empty())
          throw std::runtime_error("\"kind\" must be a non-empty string");
        entry.kind = e["kind"];
      }
      const std::string up = e.contains("up") && e["up"].is_string() ? e["up"].get<std::string>() : "+z";
      // An entry may resolve its paths against the other base than the suite's (a suite of corpus
      // meshes and of shapes kept beside it).
      fs::path entry_base = base;
      if (e.contains("paths_relative_to")) {
        if (e["paths_relative_to"] != "corpus" && e["paths_relative_to"] != "suite")
          throw std::runtime_error("\"paths_relative_to\" must be \"corpus\" or \"suite\"");
        entry_base = e["paths_relative_to"] == "corpus" ? fs::path(corpus_dir) : fs::path(path).parent_path();
      }
      const double entry_extent = e.contains("normalize_extent") && e["normalize_extent"].is_number()
                                      ? e["normalize_extent"].get<double>()
                                      : extent;
      if (e.contains("path")) entry.sources.push_back(source_of("given", e["path"], up, entry_extent, entry_base));
      if (e.contains("sources")) {
        if (!e["sources"].is_object()) throw std::runtime_error("\"sources\" must be an object {label: mesh path}");
        for (const auto& [label, v] : e["sources"].items()) {
          if (!is_store_name(label))
            throw std::runtime_error("source label '" + label + "' must be letters, digits, '.', '_' or '-'");
          if (label == "given" && e.contains("path"))
            throw std::runtime_error("source label 'given' is taken by the entry's \"path\"");
          entry.sources.push_back(source_of(label, v, up, entry_extent, entry_base));
        }
      }
      if (entry.sources.empty()) throw std::runtime_error("has no mesh: give \"path\" or \"sources\"");
      std::sort(entry.sources.begin(), entry.sources.end(),
                [](const SuiteSource& a, const SuiteSource& b) { return a.label < b.label; });
    } catch (const std::runtime_error& err) {
      entry.error = path + ": entry '" + entry.id + "' " + err.what();
      entry.sources.clear();
    }
    suite.entries.push_back(entry);
  }
  return suite;
}

}  // namespace atlas
