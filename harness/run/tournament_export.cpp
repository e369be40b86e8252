#include "harness/run/tournament_export.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "engine/image/write_image.h"
#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/load_upright.h"
#include "engine/parallel/task_pool.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/render_view.h"
#include "harness/run/provenance.h"
#include "reports/criteria.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// One object of the tournament: a row of the store and where its views go.
struct TournamentObject {
  std::string label, folder, id, mesh, up;
  double extent = 0;
  size_t prompt_index = 0;
};

/// The colour pass over white and the normal pass over black ((n + 1) / 2 times the coverage, as
/// threestudio's comp_normal is blended with zeros by the mask), as 3-channel images.
std::pair<Image, Image> tournament_images(const Frame& f, const Eigen::Vector3d& background) {
  Image rgb = Image::filled(f.width, f.height, 3, 0.f), normal = rgb;
  for (size_t p = 0; p < f.mask.size(); ++p)
    for (int c = 0; c < 3; ++c) {
      rgb.pixels[3 * p + c] = f.rgb[3 * p + c];
      // The frame's normal pass is composited over `background` on the missed samples.
      const float over_black = f.normal[3 * p + c] - (1.f - f.mask[p]) * float(background[c]);
      normal.pixels[3 * p + c] = std::clamp(over_black, 0.f, 1.f);
    }
  return {rgb, normal};
}

/// The store's rows as tournament objects, in (source, method, suite order of ids); rows with an
/// error go to `skipped`. Fills `prompts` with the prompt of each id, in the same order.
std::vector<TournamentObject> tournament_objects(const std::string& store, std::vector<std::string>& prompts,
                                                 std::vector<std::string>& ids, std::vector<std::string>& skipped) {
  std::vector<fs::path> files;
  std::error_code ec;
  const fs::path items = fs::path(store) / "items";
  for (auto it = fs::recursive_directory_iterator(items, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file() && it->path().extension() == ".json" &&
        it->path().filename().string().find(".tmp.") == std::string::npos)
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  std::vector<nlohmann::json> records;
  for (const fs::path& p : files) records.push_back(read_json_object(p.string(), "item record"));
  if (records.empty()) throw std::invalid_argument(store + ": the store has no item records (run `atlas-bench run` first)");
  // Prompt indices follow the ids in the records' sorted order, first seen first.
  std::map<std::string, size_t> index;
  for (const nlohmann::json& r : records) {
    const std::string id = r.value("id", "");
    if (index.count(id)) continue;
    index[id] = ids.size();
    ids.push_back(id);
    const std::string prompt = r.contains("prompt") && r["prompt"].is_string() ? r["prompt"].get<std::string>() : "";
    prompts.push_back(prompt.empty() ? id : prompt);
  }
  std::vector<TournamentObject> out;
  for (const nlohmann::json& r : records) {
    TournamentObject o;
    o.id = r.value("id", "");
    const std::string source = r.value("source", ""), method = r.value("method", "");
    o.label = source + "/" + method + "/" + o.id;
    o.folder = source + "-" + method;
    o.prompt_index = index.at(o.id);
    if (r.contains("error") && r["error"].is_string()) {
      skipped.push_back(o.label + ": " + r["error"].get<std::string>());
      continue;
    }
    if (r.contains("refined_mesh") && r["refined_mesh"].is_string()) {
      o.mesh = (fs::path(store) / r["refined_mesh"].get<std::string>()).string();
      o.up = "+z";  // refined meshes are stored upright
    } else {
      o.mesh = r.value("mesh", "");
      o.up = r.value("up", "+z");
      o.extent = r.contains("normalize_extent") && r["normalize_extent"].is_number()
                     ? r["normalize_extent"].get<double>()
                     : 0.0;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace

TournamentExport export_tournament(const std::string& store, const std::string& out_dir, const TournamentSettings& s,
                                   const TournamentProgress& progress) {
  if (s.views < 1 || s.size < 1 || s.spp < 1) throw std::invalid_argument("export-tournament: views, size and spp must be positive");
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !(fs::is_directory(out_dir, ec) && fs::is_empty(out_dir, ec)))
    throw std::invalid_argument(out_dir + ": exists and is not an empty folder (a tournament is written whole)");
  const nlohmann::json run = read_json_object((fs::path(store) / "run.json").string(), "run.json");
  TournamentExport result;
  std::vector<std::string> prompts, ids;
  const std::vector<TournamentObject> objects = tournament_objects(store, prompts, ids, result.skipped);
  const fs::path final_dir(out_dir);
  const fs::path work = final_dir.parent_path() / (final_dir.filename().string() + ".partial-" + std::to_string(getpid()));
  fs::remove_all(work, ec);
  fs::create_directories(work);
  OrbitRig rig;
  rig.views = s.views;
  rig.elevation_deg = s.elevation_deg;
  rig.distance = s.distance;
  rig.fovy_deg = s.fovy_deg;
  rig.endpoint = true;  // threestudio's test split: linspace(0, 360, n_test_views)
  ShadeSettings shade;
  shade.spp = s.spp;
  shade.depth = false;
  nlohmann::json cameras;
  size_t done = 0;
  for (const TournamentObject& o : objects) {
    const Mesh mesh = load_upright(o.mesh, o.up, MassConvention::kAtlas3d, o.extent);
    const RenderScene scene(mesh, nullptr);
    const Eigen::Vector3d centre = 0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
    const std::vector<Camera> views = orbit_cameras(rig, centre, s.size, s.size);
    if (cameras.is_null()) cameras = cameras_json(views);
    const fs::path dir = work / "methods" / o.folder / std::to_string(o.prompt_index) / "0";
    fs::create_directories(dir);
    parallel_for(views.size(), [&](size_t k) {
      const Frame f = render_view(scene, views[k], shade);
      const auto [rgb, normal] = tournament_images(f, shade.background);
      write_image((dir / ("rgb_" + std::to_string(k) + ".png")).string(), rgb);
      write_image((dir / ("normal_" + std::to_string(k) + ".png")).string(), normal);
    });
    if (std::find(result.methods.begin(), result.methods.end(), o.folder) == result.methods.end())
      result.methods.push_back(o.folder);
    ++result.objects;
    if (progress) progress(++done, objects.size(), o.label);
  }
  nlohmann::json criteria = nlohmann::json::array();
  for (const Criterion& c : gpteval3d_criteria()) criteria.push_back({c.gpteval3d_name, c.question});
  write_file_atomic((work / "config.json").string(),
                    json_text(nlohmann::json{{"criteria", criteria},
                                             {"ensembles", nullptr},
                                             {"gpt_prompts", nlohmann::json::array()},
                                             {"methods", result.methods}}) +
                        "\n");
  write_file_atomic((work / "prompts.json").string(), json_text(nlohmann::json(prompts)) + "\n");
  nlohmann::json index = nlohmann::json::object();
  for (size_t k = 0; k < ids.size(); ++k) index[std::to_string(k)] = ids[k];
  nlohmann::json about = provenance("judge export-tournament");
  about.update({{"store", store},
                {"suite", run.value("suite", nlohmann::json::object())},
                {"methods", result.methods},
                {"method_folders", "<source>-<method> of the store's rows"},
                {"prompt_ids", index},
                {"seed_folder", "0"},
                {"views",
                 {{"count", s.views},
                  {"size", s.size},
                  {"elevation_deg", s.elevation_deg},
                  {"distance", s.distance},
                  {"fovy_deg", s.fovy_deg},
                  {"spp", s.spp},
                  {"azimuths", "linspace(0, 360, views): threestudio's test split, view 0 from +x, z up"},
                  {"centre", "each mesh's bounding-box centre"},
                  {"cameras", cameras}}},
                {"rgb", "shaded (head light, ambient 0.3) over white, RGB"},
                {"normal", "(n + 1) / 2 of the world normal, blended with black by coverage (threestudio's comp_normal)"},
                {"skipped", result.skipped},
                {"gpt_prompts",
                 "config.json names no GPT prompts: copy gpt_prompts/ and the \"ensembles\" and \"gpt_prompts\" of "
                 "GPTEval3D's data/tournament-v0/config.json to run its gpt_eval_alpha.py"}});
  write_file_atomic((work / "atlas_bench.json").string(), json_text(about) + "\n");
  if (fs::exists(final_dir, ec)) fs::remove(final_dir, ec);  // the empty folder it may have been
  fs::rename(work, final_dir);
  result.prompts = prompts.size();
  return result;
}

}  // namespace atlas
