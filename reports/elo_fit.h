// Elo ratings as GPTEval3D fits them: the maximum-likelihood Bradley-Terry model on a win-count
// matrix, P(i beats j) = 1 / (1 + 10^((e_j - e_i) / 400)), a draw a win for both, everyone
// starting at 1000; anchored or frozen ratings held fixed; bootstrap intervals over prompts.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace atlas {

/// One game: `a` against `b` on one prompt; `result` 1 a won, 0 b won, 0.5 a draw.
struct Game {
  std::string prompt, a, b;
  double result = 0.5;
};

/// What is fixed and how the interval is drawn.
struct EloSettings {
  std::map<std::string, double> fixed;  ///< anchors and a frozen board's ratings: held, not fitted
  int resamples = 1000;                 ///< bootstrap resamples over prompts (0: no interval)
  double level = 0.95;
  uint64_t seed = 0;
  std::string key;  ///< names the bootstrap's draws (e.g. the criterion)
  /// Where the free ratings of a group that met no fixed one sit: false, a mean of 1000; true,
  /// where GPTEval3D's own fit leaves them (its Adam schedule run on the win counts: every rating
  /// from 1000, lr 0.1, betas 0.9 and 0.999, eps 1e-8, 10,000 full-batch steps; the group and its
  /// interval moved by one constant). Anchored groups are the same either way.
  bool gpteval3d_gauge = false;
};

/// One method's rating.
struct EloRating {
  double elo = 1000;
  double low = 1000, high = 1000;  ///< the bootstrap interval (the rating itself when fixed or not drawn)
  int games = 0;
  double wins = 0;  ///< a draw counts half
  bool fixed = false;
};

/// A fit of every method in the games and every fixed one.
struct EloFit {
  std::map<std::string, EloRating> ratings;
  std::vector<std::string> notes;  ///< regularisation, disconnected groups, resamples that needed help
  bool regularised = false;        ///< the point fit added virtual draws (see fit_elo)
};

/// The ratings that maximise the Bradley-Terry likelihood of the win counts A (a draw adds one win
/// to each side), by Newton's method on the free ratings. Free ratings of a group of methods that
/// met no fixed one keep a mean of 1000 (GPTEval3D's Adam fit lets its mean drift: its ratings then
/// differ from these by one constant; with an anchor they are the same, docs/protocol.md §3.6).
/// When the likelihood has no maximum (a method never won or never lost within its group, so
/// its rating runs off to infinity), every pair that met gets half a virtual draw and a note says
/// who; a fit that needs no help is the plain maximum-likelihood one.
EloFit fit_elo(const std::vector<Game>& games, const EloSettings& settings);

}  // namespace atlas
