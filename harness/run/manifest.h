// Corpus manifests (prompts/*.json): lists of meshes with their prompts and up axes.
#pragma once

#include <string>
#include <vector>

#include "run/mesh_item.h"

namespace atlas {

/// The directory manifest paths are relative to: $ATLAS_BENCH_CORPUS, else
/// ${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal (where scripts/setup.sh extracts it).
std::string default_corpus_dir();

/// Reads the manifest's "meshes" array ({id, prompt, path, up} each), resolving paths against
/// `corpus_dir`; a top-level "normalize_extent" (metres) applies to every entry. An unusable entry becomes an item with `error` set; an unreadable manifest
/// throws std::runtime_error naming the file.
std::vector<MeshItem> load_manifest(const std::string& manifest_path, const std::string& corpus_dir);

}  // namespace atlas
