#include "reports/store_rows.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/io/read_json.h"
#include "reports/item_check.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::optional<double> number(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::string text(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

std::optional<bool> flag(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

ReportRow row_of(const nlohmann::json& j) {
  ReportRow r;
  r.id = text(j, "id");
  r.prompt = text(j, "prompt");
  r.source = text(j, "source");
  r.method = text(j, "method");
  r.error = j.contains("error") && j["error"].is_string() ? j["error"].get<std::string>() : "";
  r.trd = number(j, "trd");
  if (j.contains("standable_static") && j["standable_static"].is_boolean())
    r.standable_static = j["standable_static"].get<bool>();
  r.margin_rad = number(j, "stability_margin_rad");
  if (j.contains("perturbation") && j["perturbation"].is_object()) {
    const nlohmann::json& p = j["perturbation"];
    if (p.contains("phi_max") && p.contains("success_rate") && p["phi_max"].size() == p["success_rate"].size()) {
      r.phi_max = p["phi_max"].get<std::vector<double>>();
      r.success_rate = p["success_rate"].get<std::vector<double>>();
    }
  }
  r.dso_angle_deg = number(j, "dso_angle_deg");
  r.dso_unstable = flag(j, "dso_unstable");
  r.authors_dt_unstable = flag(j, "authors_dt_unstable");
  r.clip = number(j, "clip_score");
  r.clip_status = text(j, "clip_status");
  if (j.contains("refine_cost") && j["refine_cost"].is_object()) {
    const nlohmann::json& c = j["refine_cost"];
    r.refined = true;
    if (auto v = number(c, "chamfer_fraction_of_diagonal")) r.chamfer_pct = 100 * *v;
    if (auto v = number(c, "hausdorff_fraction_of_diagonal")) r.hausdorff_pct = 100 * *v;
    // The reported change (of the bounding box's volume for a thin shape), else the older key.
    r.volume_change_pct = number(c, "volume_change_reported_percent");
    if (!r.volume_change_pct) r.volume_change_pct = number(c, "volume_change_percent");
    r.volume_against_box = text(c, "volume_change_basis") == "bounding box";
    r.fscore_dso = number(c, "fscore_dso");
    r.chamfer_dso = number(c, "chamfer_dso");
  }
  if (j.contains("render_sheets") && j["render_sheets"].is_object())
    for (const auto& [pass, file] : j["render_sheets"].items())
      if (file.is_string()) r.render_sheets[pass] = file.get<std::string>();
  r.render_fall = text(j, "render_fall");
  r.render_dir = text(j, "render_dir");
  if (j.contains("refine") && j["refine"].is_object()) {
    r.iterations = number(j["refine"], "iterations");
    r.refine_seconds = number(j["refine"], "seconds");
    r.stop_reason = text(j["refine"], "stop_reason");
  }
  return r;
}

}  // namespace

nlohmann::json row_record(const ReportRow& r) {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"id", r.id},
                      {"prompt", r.prompt},
                      {"source", r.source},
                      {"method", r.method},
                      {"trd", opt(r.trd)},
                      {"stability_margin_rad", opt(r.margin_rad)},
                      {"dso_angle_deg", opt(r.dso_angle_deg)}};
  j["error"] = r.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  j["standable_static"] = r.standable_static ? nlohmann::json(*r.standable_static) : nlohmann::json(nullptr);
  j["dso_unstable"] = r.dso_unstable ? nlohmann::json(*r.dso_unstable) : nlohmann::json(nullptr);
  j["authors_dt_unstable"] = r.authors_dt_unstable ? nlohmann::json(*r.authors_dt_unstable) : nlohmann::json(nullptr);
  if (!r.phi_max.empty()) j["perturbation"] = {{"phi_max", r.phi_max}, {"success_rate", r.success_rate}};
  if (r.clip) j["clip_score"] = *r.clip;
  if (r.refined)
    j["refine_cost"] = {{"chamfer_fraction_of_diagonal",
                         r.chamfer_pct ? nlohmann::json(*r.chamfer_pct / 100) : nlohmann::json(nullptr)},
                        {"hausdorff_fraction_of_diagonal",
                         r.hausdorff_pct ? nlohmann::json(*r.hausdorff_pct / 100) : nlohmann::json(nullptr)},
                        {"volume_change_reported_percent", opt(r.volume_change_pct)},
                        {"volume_change_basis", r.volume_against_box ? "bounding box" : "volume"},
                        {"fscore_dso", opt(r.fscore_dso)},
                        {"chamfer_dso", opt(r.chamfer_dso)}};
  if (!r.render_sheets.empty()) j["render_sheets"] = r.render_sheets;
  if (!r.render_fall.empty()) j["render_fall"] = r.render_fall;
  if (!r.render_dir.empty()) j["render_dir"] = r.render_dir;
  if (r.iterations || !r.stop_reason.empty())
    j["refine"] = {
        {"iterations", opt(r.iterations)}, {"seconds", opt(r.refine_seconds)}, {"stop_reason", r.stop_reason}};
  return j;
}

StoreView read_store(const std::string& root) {
  StoreView view;
  view.root = root;
  std::error_code file_ec;
  if (fs::is_regular_file(root, file_ec)) {
    const nlohmann::json doc = read_json_object(root, "store summary");
    if (!doc.contains("run") || !doc["run"].is_object() || !doc.contains("rows") || !doc["rows"].is_array())
      throw std::invalid_argument(root + ": not a store summary (expected \"run\" and \"rows\")");
    view.run = doc["run"];
    for (const auto& j : doc["rows"]) view.rows.push_back(row_of(j));
    std::sort(view.rows.begin(), view.rows.end(), [](const ReportRow& a, const ReportRow& b) {
      return std::tie(a.source, a.method, a.id) < std::tie(b.source, b.method, b.id);
    });
    return view;
  }
  const fs::path run = fs::path(root) / "run.json";
  if (!fs::is_regular_file(run, file_ec))
    throw std::invalid_argument(run.string() + ": cannot open (is " + root + " a results store of `atlas-bench run`?)");
  view.run = read_json_object(run.string(), "run.json");
  const fs::path items = fs::path(root) / "items";
  std::error_code ec;
  std::vector<fs::path> records;
  if (fs::is_directory(items, ec)) {
    for (auto it = fs::recursive_directory_iterator(items, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      const fs::path& p = it->path();
      if (it->is_regular_file() && p.extension() == ".json" && p.filename().string().find(".tmp.") == std::string::npos)
        records.push_back(p);
    }
  }
  std::sort(records.begin(), records.end());  // so that "the first bad item" is the same on every run
  for (const fs::path& p : records) {
    // One bad item refuses the store: a report without it would state a result the store does not hold.
    const nlohmann::json item = read_json_object(p.string(), "item record");
    if (const std::string problem = item_problem(item, view.run); !problem.empty())
      throw std::invalid_argument(p.string() + ": " + problem);
    ReportRow r = row_of(item);
    r.record = fs::relative(p, root).string();
    view.rows.push_back(std::move(r));
  }
  std::sort(view.rows.begin(), view.rows.end(), [](const ReportRow& a, const ReportRow& b) {
    return std::tie(a.source, a.method, a.id) < std::tie(b.source, b.method, b.id);
  });
  const fs::path elo = fs::path(root) / "judging" / "elo.json";
  if (fs::is_regular_file(elo, ec)) view.elo = read_json_object(elo.string(), "Elo board");
  const fs::path tally = fs::path(root) / "tally.csv";
  if (fs::is_regular_file(tally, ec)) {
    std::ifstream in(tally, std::ios::binary);
    if (!in) throw std::invalid_argument(tally.string() + ": cannot open the run's trials");
    std::ostringstream text;
    text << in.rdbuf();
    view.tally_csv = text.str();
    view.tally_path = tally.string();
  }
  return view;
}

std::string row_label(const ReportRow& r) { return r.source + "/" + r.method; }

std::optional<double> success_at(const ReportRow& r, double phi) {
  for (size_t k = 0; k < r.phi_max.size(); ++k)
    if (std::abs(r.phi_max[k] - phi) < 1e-9) return r.success_rate[k];
  return std::nullopt;
}

std::optional<bool> stands(const ReportRow& r, double threshold) {
  if (!r.trd) return std::nullopt;
  return *r.trd <= threshold;
}

}  // namespace atlas
