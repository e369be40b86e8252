// A results store's rows as a GPTEval3D tournament (its assets/data_format.md): config.json,
// prompts.json and methods/<method>/<prompt index>/<seed>/rgb_<view>.png and normal_<view>.png,
// rendered from threestudio's test cameras, so GPTEval3D's own gpt_eval_alpha.py runs on them.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace atlas {

/// How the views are rendered: threestudio's test split (n_test_views 120 at 512 x 512, elevation
/// 15 degrees, fovy 70 degrees, azimuths linspace(0, 360, 120)) at Atlas3D's camera distance 2.0.
struct TournamentSettings {
  int views = 120;
  int size = 512;
  double distance = 2.0;
  double elevation_deg = 15;
  double fovy_deg = 70;
  int spp = 4;  ///< samples per pixel
};

/// What an export wrote.
struct TournamentExport {
  std::vector<std::string> methods;  ///< the method folders, one per source/method group of the store
  size_t prompts = 0;                ///< entries of prompts.json
  size_t objects = 0;                ///< (method, prompt) folders rendered
  std::vector<std::string> skipped;  ///< rows left out (their record has an error), with why
};

/// Called after each object: how many of how many are done, and which ("source/method/id").
using TournamentProgress = std::function<void(size_t done, size_t total, const std::string& row)>;

/// Writes the tournament of the store at `store` into `out_dir` (which must not exist, or be an
/// empty folder): every row without an error, its mesh (the refined one for a refinement, else the
/// source as the run placed it) rendered with views 0 .. views-1 as rgb_<i>.png (shaded, over
/// white) and normal_<i>.png ((n + 1) / 2 of the world normal, over black: threestudio's
/// comp_normal), unpadded indices, RGB. Method folders are "<source>-<method>"; prompt indices
/// follow the store's ids in sorted order; the seed folder is 0. Also config.json (GPTEval3D's six
/// criteria in its order, "ensembles": null, no GPT prompts of its own), prompts.json and
/// atlas_bench.json (provenance, the folder and index maps, the cameras). Everything is written
/// under a temporary sibling folder renamed at the end. Throws std::invalid_argument naming the file
/// for a store that does not read or an out_dir that is not empty.
TournamentExport export_tournament(const std::string& store, const std::string& out_dir,
                                   const TournamentSettings& settings, const TournamentProgress& progress);

}  // namespace atlas
