#include "reports/criteria.h"

#include <sstream>
#include <stdexcept>
#include <string>

namespace atlas {

const std::vector<Criterion>& gpteval3d_criteria() {
  static const std::vector<Criterion> all = {
      {"text-asset-alignment", "text-asset alignment",
       "Which of the two objects, colour and shape together, matches the prompt better?", "[0] Text-Asset Alignment"},
      {"3d-plausibility", "3D plausibility",
       "Which object could exist as a physical thing, with one coherent body and no floating or duplicated parts?",
       "[1] 3D Plausibility"},
      {"text-geometry-alignment", "text-geometry alignment",
       "Ignoring colour, which object's shape (the normal maps) matches the prompt better?",
       "[2] Text-Geometry Alignment"},
      {"texture-details", "texture details",
       "Which object has the sharper, richer and more consistent surface colouring?", "[3] Texture Details"},
      {"geometry-details", "geometry details",
       "Which object's normal maps show finer, cleaner shape detail without noise or holes?", "[4] Geometry Details"},
      {"overall", "overall", "All things considered, which object is the better result for the prompt?", "[5] Overall"},
  };
  return all;
}

const Criterion& criterion(const std::string& id) {
  std::string ids;
  for (const Criterion& c : gpteval3d_criteria()) {
    if (c.id == id) return c;
    ids += (ids.empty() ? "" : ", ") + c.id;
  }
  throw std::invalid_argument("unknown criterion '" + id + "' (the criteria: " + ids + ")");
}

int gpteval3d_index(const Criterion& c) {
  const std::vector<Criterion>& all = gpteval3d_criteria();
  for (size_t i = 0; i < all.size(); ++i)
    if (all[i].id == c.id) return static_cast<int>(i);
  throw std::invalid_argument("unknown criterion '" + c.id + "'");
}

const Criterion& criterion_from_key(const std::string& key) {
  const std::vector<Criterion>& all = gpteval3d_criteria();
  for (size_t i = 0; i < all.size(); ++i)
    if (key == all[i].id || key == std::to_string(i) || key == all[i].gpteval3d_name) return all[i];
  std::string forms;
  for (size_t i = 0; i < all.size(); ++i)
    forms += (i ? "; " : "") + all[i].id + ", " + std::to_string(i) + ", " + all[i].gpteval3d_name;
  throw std::invalid_argument("unknown criterion '" + key +
                              "' (each is keyed by its id, GPTEval3D's index or its name there: " + forms + ")");
}

std::vector<Criterion> parse_criteria(const std::string& list) {
  if (list.empty()) return gpteval3d_criteria();
  std::vector<Criterion> out;
  std::stringstream in(list);
  for (std::string id; std::getline(in, id, ',');) {
    if (id.empty()) continue;
    const Criterion& c = criterion(id);
    for (const Criterion& seen : out)
      if (seen.id == c.id) throw std::invalid_argument("criterion '" + id + "' named twice");
    out.push_back(c);
  }
  if (out.empty()) throw std::invalid_argument("no criterion named in '" + list + "'");
  return out;
}

}  // namespace atlas
