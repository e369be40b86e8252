// `atlas-bench judge plan`: which objects a judge compares (pairs of source/method on each
// prompt), which side each is shown on (drawn from the seed), and one bundle per (prompt, pair):
// a PNG of the two objects side by side, each a 2 x 2 grid of views with RGB over normal maps as
// GPTEval3D lays them out, and a JSON with the prompt, the sides, the views and the questions.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/image/image.h"
#include "reports/judgments.h"

namespace atlas {

/// What to plan.
struct PlanSettings {
  std::string pairs;                      ///< "A:B[,C:D]", each side "source/method" or "method"
  std::string criteria;                   ///< comma-separated criterion ids (empty: GPTEval3D's six)
  std::vector<int> views{0, 30, 60, 90};  ///< in the 120-view numbering (azimuth 3 v degrees), four of them
  uint64_t seed = 0;
  std::string tool_version;  ///< recorded in plan.json
};

/// What was planned.
struct Plan {
  std::vector<std::string> bundles;  ///< bundle names, in plan order
  std::vector<std::string> skipped;  ///< "prompt A vs B: why" for pairs with no bundle
};

/// The pairs of store labels that `pairs` names among `labels` (a run's "source/method" groups): a
/// bare method is taken within each source that has both sides, or within the other side's
/// source. Throws std::invalid_argument naming what matches nothing.
std::vector<std::pair<std::string, std::string>> resolve_pairs(const std::string& pairs,
                                                               const std::vector<std::string>& labels);

/// A bundle's `rows`: what it shows, the first 16 hex digits of the SHA-256 of each side's
/// pixels as the judge sees them ("left+right"). A judgment recorded with other rows judged other
/// pictures (the store's results changed since): it does not count for this bundle. A rerun that
/// reproduces its results bit for bit keeps the rows, and so its judgments.
std::string bundle_rows(const Image& left, const Image& right);

/// Judgments `js` without those made on pictures the current plan no longer shows: a judgment
/// whose `rows` is set and differs from those of the current bundle of the same prompt and pair
/// (its sides in either order). Judgments without rows (imported, or from before rows were
/// recorded), and those of pairs the plan no longer has, are kept. `dropped` gets how many were
/// left out.
std::vector<Judgment> current_judgments(const std::vector<Judgment>& js, const std::vector<nlohmann::json>& bundles,
                                        int* dropped);

/// Writes STORE/judging/plan.json and STORE/judging/bundles/<name>.{png,json} from the store's
/// records and render folders (the render metric's views; views the run did not render are an
/// error naming the folder). Bundles no longer in the plan are removed; judgments stay. The same
/// store and settings give byte-identical files. Throws std::invalid_argument on bad settings.
Plan write_plan(const std::string& store, const PlanSettings& settings);

/// The bundle documents of STORE/judging/plan.json, in plan order. Throws std::invalid_argument
/// naming the file when there is no plan (run `atlas-bench judge plan` first) or it is unreadable.
std::vector<nlohmann::json> read_bundles(const std::string& store);

}  // namespace atlas
