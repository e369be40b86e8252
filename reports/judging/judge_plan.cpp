#include "reports/judging/judge_plan.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "engine/image/contact_sheet.h"
#include "engine/image/oiio_library.h"
#include "engine/image/write_image.h"
#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/sha256.h"
#include "engine/io/write_atomic.h"
#include "engine/parallel/task_pool.h"
#include "engine/random/counter_rng.h"
#include "reports/criteria.h"
#include "reports/store_rows.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// A method's store labels: those whose method part is `name`, or `name` itself when it is one.
std::vector<std::string> matching(const std::string& name, const std::vector<std::string>& labels) {
  std::vector<std::string> out;
  for (const std::string& l : labels)
    if (l == name || (name.find('/') == std::string::npos && l.substr(l.find('/') + 1) == name)) out.push_back(l);
  return out;
}

std::string source_of(const std::string& label) { return label.substr(0, label.find('/')); }

// An image file as floats in [0, 1].
Image read_png(const std::string& path) {
  const Image8 im = oiio_read_rgb8(path);
  Image out = Image::filled(im.width, im.height, 3, 0);
  for (size_t k = 0; k < im.rgb.size(); ++k) out.pixels[k] = float(im.rgb[k]) / 255.0f;
  return out;
}

// The file number of the stored view at azimuth 3 v degrees in a render folder's cameras.json.
int stored_view(const fs::path& dir, int v, const nlohmann::json& cameras) {
  const double want = std::fmod(3.0 * v, 360.0);
  const nlohmann::json& views = cameras["views"];
  for (size_t k = 0; k < views.size(); ++k)
    if (std::abs(views[k]["azimuth_deg"].get<double>() - want) < 1e-6) return int(k);
  std::string have;
  for (const auto& c : views)
    have += (have.empty() ? "" : ", ") + std::to_string(int(std::lround(c["azimuth_deg"].get<double>())));
  throw std::invalid_argument((dir / "cameras.json").string() + ": no view at azimuth " + std::to_string(int(want)) +
                              " degrees (view " + std::to_string(v) + " of 120); the run rendered azimuths " + have +
                              " (set metric_params.render.views to render more)");
}

// One side of a bundle: the chosen views, RGB in a 2 x 2 grid on top of the normal maps in another.
Image side_image(const fs::path& dir, const std::vector<int>& views) {
  const nlohmann::json cameras = read_json_object((dir / "cameras.json").string(), "cameras file");
  std::vector<Image> rgb, normal;
  for (int v : views) {
    char name[32];
    std::snprintf(name, sizeof name, "%03d.png", stored_view(dir, v, cameras));
    rgb.push_back(read_png((dir / ("rgb_" + std::string(name))).string()));
    normal.push_back(read_png((dir / ("normal_" + std::string(name))).string()));
  }
  return contact_sheet({contact_sheet(rgb, 2, 0, 1.f), contact_sheet(normal, 2, 0, 1.f)}, 1, 0, 1.f);
}

std::string file_safe(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (c == '/') c = '+';
  return s;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> resolve_pairs(const std::string& pairs,
                                                               const std::vector<std::string>& labels) {
  std::vector<std::pair<std::string, std::string>> out;
  std::string all;
  for (const std::string& l : labels) all += (all.empty() ? "" : ", ") + l;
  std::stringstream in(pairs);
  for (std::string pair; std::getline(in, pair, ',');) {
    const size_t colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw std::invalid_argument("--pairs: '" + pair + "' is not A:B");
    const std::string a = pair.substr(0, colon), b = pair.substr(colon + 1);
    if (a == b) throw std::invalid_argument("--pairs: '" + pair + "' compares a method with itself");
    const std::vector<std::string> as = matching(a, labels), bs = matching(b, labels);
    for (const auto& [name, found] : {std::pair{a, as}, std::pair{b, bs}})
      if (found.empty())
        throw std::invalid_argument("--pairs: '" + name + "' names no source/method of the run (it has " + all + ")");
    size_t before = out.size();
    for (const std::string& la : as)
      for (const std::string& lb : bs)
        if (la != lb && source_of(la) == source_of(lb)) out.push_back({la, lb});
    if (out.size() == before && as.size() == 1 && bs.size() == 1) out.push_back({as[0], bs[0]});  // two full labels
    if (out.size() == before) throw std::invalid_argument("--pairs: '" + pair + "' pairs nothing within one source");
  }
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& p : out)
    if (!seen.insert(p).second) throw std::invalid_argument("--pairs: " + p.first + ":" + p.second + " named twice");
  return out;
}

std::string bundle_rows(const Image& left, const Image& right) {
  auto digest = [](const Image& im) {
    const std::string shape =
        std::to_string(im.width) + "x" + std::to_string(im.height) + "x" + std::to_string(im.channels) + ":";
    return sha256_hex(shape +
                      std::string(reinterpret_cast<const char*>(im.pixels.data()), im.pixels.size() * sizeof(float)))
        .substr(0, 16);
  };
  return digest(left) + "+" + digest(right);
}

Plan write_plan(const std::string& store, const PlanSettings& s) {
  const std::vector<Criterion> criteria = parse_criteria(s.criteria);
  if (s.views.size() != 4) throw std::invalid_argument("--views: GPTEval3D's 2 x 2 grid needs exactly four views");
  for (int v : s.views)
    if (v < 0 || v >= 120) throw std::invalid_argument("--views: " + std::to_string(v) + " is not a view of 0..119");
  const StoreView view = read_store(store);
  std::vector<std::string> labels;
  std::map<std::string, std::map<std::string, const ReportRow*>> rows;  // label -> id -> row
  for (const ReportRow& r : view.rows) {
    const std::string l = row_label(r);
    if (rows[l].empty()) labels.push_back(l);
    rows[l][r.id] = &r;
  }
  const auto pairs = resolve_pairs(s.pairs, labels);
  struct Item {
    std::string name, prompt_id, prompt, left, right, left_dir, right_dir;
  };
  std::vector<Item> items;
  Plan plan;
  for (const auto& [a, b] : pairs)
    for (const auto& [id, ra] : rows[a]) {
      const auto it = rows[b].find(id);
      const std::string what = id + " " + a + " vs " + b + ": ";
      if (it == rows[b].end()) {
        plan.skipped.push_back(what + b + " has no row");
        continue;
      }
      const ReportRow* rb = it->second;
      if (!ra->error.empty() || !rb->error.empty()) {
        plan.skipped.push_back(what + "a row failed");
        continue;
      }
      if (ra->render_dir.empty() || rb->render_dir.empty()) {
        plan.skipped.push_back(what + "no renders (add the render metric to the run)");
        continue;
      }
      const bool a_left = unit_interval(splitmix64(splitmix64(s.seed) ^ fnv1a(id + '\0' + a + '\0' + b))) < 0.5;
      Item item{id + "__" + file_safe(a) + "__" + file_safe(b), id, ra->prompt, a_left ? a : b, a_left ? b : a, "", ""};
      item.left_dir = (fs::path(store) / (a_left ? ra : rb)->render_dir).string();
      item.right_dir = (fs::path(store) / (a_left ? rb : ra)->render_dir).string();
      items.push_back(item);
    }
  const fs::path dir = fs::path(store) / "judging";
  nlohmann::json questions = nlohmann::json::array();
  for (const Criterion& c : criteria) questions.push_back({{"id", c.id}, {"name", c.name}, {"question", c.question}});
  parallel_for(items.size(), [&](size_t k) {
    const Item& it = items[k];
    const Image left = side_image(it.left_dir, s.views), right = side_image(it.right_dir, s.views);
    write_image((dir / "bundles" / (it.name + ".png")).string(), contact_sheet({left, right}, 2, 8, 0.6f));
    nlohmann::ordered_json doc;
    doc["bundle"] = "bundles/" + it.name + ".json";
    doc["image"] = "bundles/" + it.name + ".png";
    doc["prompt_id"] = it.prompt_id;
    doc["prompt"] = it.prompt;
    doc["left"] = it.left;
    doc["right"] = it.right;
    doc["rows"] = bundle_rows(left, right);
    doc["views"] = s.views;
    doc["layout"] =
        "left object | right object; each: RGB views in a 2 x 2 grid above the normal maps of the same views";
    doc["criteria"] = questions;
    doc["answer"] =
        "one JSON object per line and criterion: {\"criterion\": ID, \"winner\": \"left\" | \"right\" | \"tie\"}";
    write_file_atomic((dir / "bundles" / (it.name + ".json")).string(), json_text(doc) + "\n");
  });
  nlohmann::ordered_json p;
  p["tool"] = "atlas-bench judge plan";
  p["version"] = s.tool_version;
  p["seed"] = s.seed;
  p["pairs"] = pairs;
  nlohmann::json ids = nlohmann::json::array();
  for (const Criterion& c : criteria) ids.push_back(c.id);
  p["criteria"] = ids;
  p["views"] = s.views;
  p["bundles"] = nlohmann::json::array();
  std::set<std::string> keep = {"plan.json"};
  for (const Item& it : items) {
    p["bundles"].push_back("bundles/" + it.name + ".json");
    keep.insert(it.name + ".png");
    keep.insert(it.name + ".json");
    plan.bundles.push_back(it.name);
  }
  p["skipped"] = plan.skipped;
  write_file_atomic((dir / "plan.json").string(), json_text(p) + "\n");
  std::error_code ec;
  for (fs::directory_iterator e(dir / "bundles", ec), end; !ec && e != end; e.increment(ec))
    if (!keep.count(e->path().filename().string())) fs::remove(e->path(), ec);
  return plan;
}

std::vector<nlohmann::json> read_bundles(const std::string& store) {
  const fs::path path = fs::path(store) / "judging" / "plan.json";
  if (!fs::is_regular_file(path))
    throw std::invalid_argument(path.string() + ": no judging plan (run `atlas-bench judge plan " + store +
                                " --pairs A:B` first)");
  const nlohmann::json plan = read_json_object(path.string(), "judging plan");
  std::vector<nlohmann::json> out;
  for (const auto& b : plan["bundles"])
    out.push_back(read_json_object((fs::path(store) / "judging" / b.get<std::string>()).string(), "judging bundle"));
  return out;
}

std::vector<Judgment> current_judgments(const std::vector<Judgment>& js, const std::vector<nlohmann::json>& bundles,
                                        int* dropped) {
  // (prompt, left, right) -> rows, with each bundle also under its sides swapped (and its rows' halves)
  std::map<std::tuple<std::string, std::string, std::string>, std::string> rows;
  for (const nlohmann::json& b : bundles) {
    const std::string r = b.value("rows", ""), id = b.value("prompt_id", ""), l = b.value("left", ""),
                      rt = b.value("right", "");
    const size_t plus = r.find('+');
    rows[{id, l, rt}] = r;
    rows[{id, rt, l}] = plus == std::string::npos ? r : r.substr(plus + 1) + "+" + r.substr(0, plus);
  }
  std::vector<Judgment> out;
  int n = 0;
  for (const Judgment& j : js) {
    const auto it = rows.find({j.prompt, j.left, j.right});
    if (!j.rows.empty() && it != rows.end() && it->second != j.rows) {
      ++n;
      continue;
    }
    out.push_back(j);
  }
  if (dropped != nullptr) *dropped = n;
  return out;
}

}  // namespace atlas
