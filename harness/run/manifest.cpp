#include "run/manifest.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace atlas {

std::string default_corpus_dir() {
  if (const char* dir = std::getenv("ATLAS_BENCH_CORPUS"); dir != nullptr && *dir != '\0') return dir;
  std::string cache;
  if (const char* c = std::getenv("ATLAS_BENCH_CACHE"); c != nullptr && *c != '\0') {
    cache = c;
  } else {
    const char* home = std::getenv("HOME");
    cache = std::string(home != nullptr ? home : ".") + "/.cache/atlas-bench";
  }
  return cache + "/cgal";
}

std::vector<MeshItem> load_manifest(const std::string& manifest_path, const std::string& corpus_dir) {
  std::ifstream in(manifest_path);
  if (!in) throw std::runtime_error(manifest_path + ": cannot open manifest");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(manifest_path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("meshes") || !doc["meshes"].is_array())
    throw std::runtime_error(manifest_path + ": expected an object with a \"meshes\" array");
  double extent = 0;
  if (doc.contains("normalize_extent")) {
    if (!doc["normalize_extent"].is_number() || doc["normalize_extent"].get<double>() < 0)
      throw std::runtime_error(manifest_path + ": \"normalize_extent\" must be a non-negative number of metres");
    extent = doc["normalize_extent"].get<double>();
  }
  std::vector<MeshItem> items;
  int index = 0;
  for (const auto& e : doc["meshes"]) {
    MeshItem item;
    item.extent = extent;
    item.id = "entry-" + std::to_string(index++);
    if (!e.is_object()) {
      item.error = manifest_path + ": " + item.id + " is not an object";
      items.push_back(item);
      continue;
    }
    if (e.contains("id") && e["id"].is_string()) item.id = e["id"];
    if (e.contains("prompt") && e["prompt"].is_string()) item.prompt = e["prompt"];
    if (e.contains("up") && e["up"].is_string()) item.up = e["up"];
    if (!e.contains("path") || !e["path"].is_string()) {
      item.error = manifest_path + ": entry '" + item.id + "' has no string field \"path\"";
    } else {
      const std::filesystem::path p(e["path"].get<std::string>());
      item.path = p.is_absolute() ? p.string() : (std::filesystem::path(corpus_dir) / p).string();
    }
    items.push_back(item);
  }
  return items;
}

}  // namespace atlas
