// The appendix tallies of the paper's real-world trials (the user study and the robot arm): a CSV of
// trials (figure, method, trial, success), counted per figure and method and pooled per method,
// each success rate with its Wilson score 95 % interval, as Markdown and LaTeX (booktabs) tables.
// Pure: text in, text out; the callers read and write the files.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace atlas {

/// The normal quantile of a two-sided 95 % interval.
inline constexpr double kWilsonZ95 = 1.959964;

/// One real-world trial: a figure made by a method, tried once (by a user, or by the robot arm).
struct Trial {
  std::string figure, method, trial;
  bool success = false;
  int line = 0;  ///< its line in the CSV (1-based), for messages
};

/// Successes out of trials, the success rate and its Wilson score interval (all fractions in [0, 1]).
struct SuccessCount {
  int successes = 0, trials = 0;
  double rate = 0, low = 0, high = 0;
};

/// The trials counted per (figure, method) and pooled over figures per method.
struct TrialTally {
  std::vector<std::string> figures;                                   ///< in order of first appearance
  std::vector<std::string> methods;                                   ///< in order of first appearance
  std::map<std::pair<std::string, std::string>, SuccessCount> cells;  ///< (figure, method); absent: no trial
  std::vector<SuccessCount> overall;  ///< per method (methods' order), every trial of the method pooled
};

/// The tally as one table of text cells: a header ("Figure", then each method), one row per figure
/// and a last row "Overall"; a cell reads "88.0 [76.2, 94.4] (44/50)" (percent, interval, counts)
/// or "-" when the figure has no trial of that method.
struct TallyTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;  ///< how to read a cell
};

/// `successes` of `trials` with the Wilson score interval at normal quantile `z`
/// (centre (p + z^2/2n) / (1 + z^2/n), half-width z sqrt(p(1-p)/n + z^2/4n^2) / (1 + z^2/n));
/// 0 trials give rate 0 and the interval [0, 1]. Throws std::invalid_argument unless
/// 0 <= successes <= trials.
SuccessCount wilson_interval(int successes, int trials, double z = kWilsonZ95);

/// The trials of a CSV text: a header row naming the columns figure, method, trial and success in
/// any order (other columns are ignored), then one row per trial; success is 1/0, true/false,
/// yes/no or success/fail (any case). Blank lines and lines starting with '#' are skipped; a field
/// may be double-quoted. Throws std::invalid_argument naming `file` and the line for a missing
/// column, a bad success value, a wrong number of fields, an empty name, a trial given twice, or no
/// trials at all.
std::vector<Trial> parse_trials(const std::string& text, const std::string& file);

/// Reads the trials file `path` as parse_trials does, so that a suite's "tally" is known to read
/// before any row runs. Throws std::invalid_argument, starting with `named_by` (e.g. the suite and
/// its key) when the file cannot be opened.
std::vector<Trial> check_trials_file(const std::string& path, const std::string& named_by);

/// The trials counted per figure and method, and pooled per method.
TrialTally tally_trials(const std::vector<Trial>& trials);

/// A success rate in percent, exact when it has at most three decimals (92.25, 90.625), else to one.
std::string percent_text(double fraction);

/// The tally's table of text cells (see TallyTable).
TallyTable tally_table(const TrialTally& tally);

/// "## <title>", the note and the table, as Markdown.
std::string tally_markdown(const TrialTally& tally, const std::string& title);

/// The table as LaTeX (booktabs; the caption is `title` and the note), "Overall" below a rule.
std::string tally_latex(const TrialTally& tally, const std::string& title);

}  // namespace atlas
