// Corpus manifests for `evaluate --manifest`: a suite read as a flat list of meshes.
#pragma once

#include <string>
#include <vector>

#include "harness/run/mesh_item.h"

namespace atlas {

/// The directory manifest paths are relative to: $ATLAS_BENCH_CORPUS, else
/// ${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}/cgal (where scripts/setup.sh extracts it).
std::string default_corpus_dir();

/// The meshes of the suite at `manifest_path` (see load_suite; relative paths resolve against
/// `corpus_dir` unless the suite says otherwise): one item per entry source, its id the entry's
/// ("<id>@<label>" for sources other than "given"). An unusable entry becomes an item with `error`
/// set; an unreadable manifest throws std::invalid_argument naming the file.
std::vector<MeshItem> load_manifest(const std::string& manifest_path, const std::string& corpus_dir);

}  // namespace atlas
