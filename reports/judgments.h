// Judgment records: one line of judging/judgments.jsonl per (prompt, pair, criterion), whichever
// judge wrote it (an external command, the human judging page, an automatic proxy), and
// GPTEval3D's judgment file.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// One verdict on one criterion for two objects shown left and right.
struct Judgment {
  std::string prompt;       ///< prompt id
  std::string left, right;  ///< "source/method" of each side
  std::string criterion;    ///< a criterion id (see criteria.h)
  std::string winner;       ///< "left", "right" or "tie"
  std::string judge;        ///< who judged: "proxy:physics", "human:NAME", "command:NAME", ...
  std::string bundle;       ///< the bundle shown, relative to judging/ (empty when imported from elsewhere)
  std::string time;         ///< when, ISO 8601 UTC
  std::string rows;         ///< the bundle's `rows`: which results were shown (empty when unknown)
};

/// `j` as its one-line JSON object (keys in the record's order).
std::string judgment_line(const Judgment& j);

/// The judgment in one line of a judgments file. Throws std::invalid_argument saying what is
/// wrong (not JSON, a missing or non-string key, an unknown criterion or winner, left == right).
Judgment parse_judgment(const std::string& line);

/// A judgments file read back.
struct JudgmentsFile {
  std::vector<Judgment> judgments;  ///< in file order; a later line for the same (prompt, left, right, criterion,
                                    ///< judge) replaces an earlier one
  std::vector<std::string>
      rejected;  ///< "FILE:LINE: why" for lines that are not records (a cut-off last line included)
};

/// Reads `path` (a missing file has no judgments).
JudgmentsFile read_judgments(const std::string& path);

/// Appends `js` to the judgments file `path` in one atomic append (see io/append_lines.h).
void append_judgments(const std::string& path, const std::vector<Judgment>& js);

/// The current time as ISO 8601 UTC to the second ("2026-12-17T01:02:03Z").
std::string utc_now();

/// GPTEval3D's judgment file (its comparisons.json): {criterion index: [{"m1", "m2", "result"}]},
/// result -1 when m1 won, 0 a draw, 1 when m2 won; m1 is the left object. Keyed "0" to "5" as its
/// tournament code reads the file back (comparisons[str(cid)]).
nlohmann::json to_gpteval3d(const std::vector<Judgment>& js);

/// Judgments from GPTEval3D's file, each criterion keyed by our id, its index or its config.json
/// name (criterion_from_key): game k of criterion C gets prompt "gpteval3d-C-k" (the file names no
/// prompts), judge `judge`. Throws std::invalid_argument naming `source` and the entry.
std::vector<Judgment> from_gpteval3d(const nlohmann::json& doc, const std::string& judge, const std::string& source);

}  // namespace atlas
