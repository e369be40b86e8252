// GPTEval3D's six criteria: what a judge is asked about two objects, one rating each.
#pragma once

#include <string>
#include <vector>

namespace atlas {

/// One criterion: its id (used on the command line and in records), its name, the question, and
/// its name in GPTEval3D's tournament config.json ("[5] Overall").
struct Criterion {
  std::string id, name, question, gpteval3d_name;
};

/// GPTEval3D's six criteria in its order: text-asset alignment, 3D plausibility, text-geometry
/// alignment, texture details, geometry details, overall.
const std::vector<Criterion>& gpteval3d_criteria();

/// The criterion with id `id`; throws std::invalid_argument listing the ids when there is none.
const Criterion& criterion(const std::string& id);

/// GPTEval3D's index of `c`, 0 to 5: how its tournament code keys comparisons (comparisons[cid]).
int gpteval3d_index(const Criterion& c);

/// The criterion a judgment file keys by `key`: our id ("overall"), GPTEval3D's index ("5", its
/// int key after a JSON round trip) or its config.json name ("[5] Overall"). Throws
/// std::invalid_argument listing the three forms when `key` is none of them.
const Criterion& criterion_from_key(const std::string& key);

/// The criteria named in a comma-separated list of ids (empty: all six).
std::vector<Criterion> parse_criteria(const std::string& list);

}  // namespace atlas
