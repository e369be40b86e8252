// `atlas-bench judge page`: a static page (no server) for human judges. It shows each planned
// bundle with its prompt and per-criterion buttons (keys: left arrow / A, right arrow / L, down
// arrow / T for a tie), keeps progress in the browser, and exports judgments.jsonl for
// `atlas-bench judge import`.
#pragma once

#include <string>

namespace atlas {

/// Writes STORE/judging/judge.html for the store's plan and returns its path. Throws
/// std::invalid_argument when there is no plan.
std::string write_judge_page(const std::string& store);

}  // namespace atlas
