#include "reports/criteria.h"

#include <sstream>
#include <stdexcept>

namespace atlas {

const std::vector<Criterion>& gpteval3d_criteria() {
  static const std::vector<Criterion> all = {
      {"text-asset-alignment", "text-asset alignment",
       "Which of the two objects, colour and shape together, matches the prompt better?"},
      {"3d-plausibility", "3D plausibility",
       "Which object could exist as a physical thing, with one coherent body and no floating or duplicated parts?"},
      {"text-geometry-alignment", "text-geometry alignment",
       "Ignoring colour, which object's shape (the normal maps) matches the prompt better?"},
      {"texture-details", "texture details",
       "Which object has the sharper, richer and more consistent surface colouring?"},
      {"geometry-details", "geometry details",
       "Which object's normal maps show finer, cleaner shape detail without noise or holes?"},
      {"overall", "overall", "All things considered, which object is the better result for the prompt?"},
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
