// The Elo board of a set of judgments: one Bradley-Terry fit per criterion, its JSON document
// (judging/elo.json in a store, or `elo --json`) and its Markdown table.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/elo_fit.h"
#include "reports/judgments.h"

namespace atlas {

/// How a board is made.
struct BoardSettings {
  std::vector<std::string> criteria;      ///< criterion ids to rate (empty: every one the judgments have)
  std::string judge;                      ///< only this judge's records (empty: all)
  std::map<std::string, double> anchors;  ///< method -> fixed rating, every criterion
  nlohmann::json frozen;                  ///< an earlier board whose ratings stay fixed (null: none)
  int resamples = 1000;
  uint64_t seed = 0;
  bool gpteval3d_gauge = false;  ///< EloSettings::gpteval3d_gauge
};

/// The games of one criterion: a left win is 1 for the left method (a draw 0.5), keyed by prompt.
std::vector<Game> games_of(const std::vector<Judgment>& js, const std::string& criterion, const std::string& judge);

/// The board: {"settings", "criteria": {C: {"name", "judges", "proxy", "games", "notes",
/// "ratings": {M: {"elo", "ci": [lo, hi], "games", "wins", "fixed"}}}}}. A judge whose name starts
/// with "proxy:" is an automatic proxy, and its criteria say so. Throws std::invalid_argument when a
/// named criterion has no judgments.
nlohmann::json elo_board(const std::vector<Judgment>& js, const BoardSettings& settings);

/// The board as Markdown: one table per criterion (method, Elo, interval, games, wins), with the
/// judges and notes under it.
std::string elo_board_markdown(const nlohmann::json& board);

}  // namespace atlas
