#include "harness/run/manifest.h"

#include <cstdlib>

#include "harness/run/suite.h"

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
  const Suite suite = load_suite(manifest_path, corpus_dir, PathBase::kCorpus);
  std::vector<MeshItem> items;
  for (const SuiteEntry& e : suite.entries) {
    if (!e.error.empty()) {
      items.push_back(MeshItem{e.id, "", "+z", e.prompt, 0, e.error});
      continue;
    }
    for (const SuiteSource& s : e.sources)
      items.push_back(MeshItem{s.label == "given" ? e.id : e.id + "@" + s.label, s.path, s.up, e.prompt, s.extent, ""});
  }
  return items;
}

}  // namespace atlas
