// `atlas-bench judge run`: every planned bundle not yet judged by this judge goes to the judge (an
// external command, or an automatic proxy), and its verdicts are appended to judging/judgments.jsonl
// (one atomic append per bundle, so a run killed at any moment resumes where it stopped).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace atlas {

/// Which judge, and how it is run.
struct JudgeRunSettings {
  std::string command;  ///< an external judge's shell command (empty: `proxy` judges)
  std::string proxy;    ///< "clip" or "physics" when no command is given
  std::string name;     ///< the judge's name in the records (default: "command:<program>" or "proxy:<kind>")
  double timeout_seconds = 600;
  std::function<void(int done, int total, const std::string& bundle, const std::string& error)>
      progress;  ///< after each bundle (may be empty)
};

/// What a run did.
struct JudgeRunResult {
  std::string judge;
  int bundles = 0;                  ///< in the plan
  int already = 0;                  ///< judged before this run
  int judged = 0;                   ///< judged now
  std::vector<std::string> errors;  ///< "bundle: why", also in judging/judge_errors.jsonl; tried again next run
};

/// The name a judge's records carry under `settings`.
std::string judge_name(const JudgeRunSettings& settings);

/// Judges the pending bundles of `store`'s plan, in parallel on the task pool. A failure of one
/// bundle (malformed output, a timeout, a non-zero exit, a proxy without its numbers) is recorded
/// and skipped, never turned into a tie. Throws std::invalid_argument on bad settings or no plan.
JudgeRunResult run_judge(const std::string& store, const JudgeRunSettings& settings);

}  // namespace atlas
