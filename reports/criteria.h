// GPTEval3D's six criteria: what a judge is asked about two objects, one rating each.
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// One criterion: its id (used on the command line and in records), its name and the question.
struct Criterion {
  std::string id, name, question;
};

/// GPTEval3D's six criteria in its order: text-asset alignment, 3D plausibility, text-geometry
/// alignment, texture details, geometry details, overall.
const std::vector<Criterion>& gpteval3d_criteria();

/// The criterion with id `id`; throws std::invalid_argument listing the ids when there is none.
const Criterion& criterion(const std::string& id);

/// The criteria named in a comma-separated list of ids (empty: all six).
std::vector<Criterion> parse_criteria(const std::string& list);

}  // namespace atlas
