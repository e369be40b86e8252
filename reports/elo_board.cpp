#include "reports/elo_board.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "engine/io/number_text.h"
#include "reports/criteria.h"

namespace atlas {
namespace {}  // namespace

std::vector<Game> games_of(const std::vector<Judgment>& js, const std::string& criterion, const std::string& judge) {
  std::vector<Game> games;
  for (const Judgment& j : js) {
    if (j.criterion != criterion || (!judge.empty() && j.judge != judge)) continue;
    games.push_back({j.prompt, j.left, j.right, j.winner == "left" ? 1.0 : j.winner == "right" ? 0.0 : 0.5});
  }
  return games;
}

nlohmann::json elo_board(const std::vector<Judgment>& js, const BoardSettings& s) {
  std::vector<std::string> ids = s.criteria;
  if (ids.empty()) {
    std::set<std::string> present;
    for (const Judgment& j : js)
      if (s.judge.empty() || j.judge == s.judge) present.insert(j.criterion);
    for (const Criterion& c : gpteval3d_criteria())
      if (present.count(c.id)) ids.push_back(c.id);
  }
  nlohmann::json board = {
      {"settings",
       {{"anchors", s.anchors},
        {"frozen", !s.frozen.is_null()},
        {"judge", s.judge.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.judge)},
        {"bootstrap", {{"resamples", s.resamples}, {"seed", s.seed}, {"level", 0.95}, {"over", "prompts"}}},
        {"model", "Bradley-Terry, P(i beats j) = 1 / (1 + 10^((e_j - e_i) / 400)), a draw a win for both, start 1000"},
        {"fit", "maximum likelihood by Newton's method"},
        {"gauge", s.gpteval3d_gauge ? "gpteval3d: free groups where GPTEval3D's Adam fit leaves their mean"
                                    : "mean: free groups keep a mean of 1000"}}},
      {"criteria", nlohmann::json::object()}};
  for (const std::string& id : ids) {
    const Criterion& c = criterion(id);
    const std::vector<Game> games = games_of(js, id, s.judge);
    if (games.empty())
      throw std::invalid_argument("no judgments for criterion '" + id + "'" +
                                  (s.judge.empty() ? "" : " by judge '" + s.judge + "'"));
    EloSettings es;
    es.fixed = s.anchors;
    if (s.frozen.is_object() && s.frozen.contains("criteria") && s.frozen["criteria"].contains(id))
      for (const auto& [name, r] : s.frozen["criteria"][id]["ratings"].items()) es.fixed[name] = r["elo"].get<double>();
    es.resamples = s.resamples;
    es.seed = s.seed;
    es.key = "elo/" + id;
    es.gpteval3d_gauge = s.gpteval3d_gauge;
    const EloFit fit = fit_elo(games, es);
    std::set<std::string> judges;
    for (const Judgment& j : js)
      if (j.criterion == id && (s.judge.empty() || j.judge == s.judge)) judges.insert(j.judge);
    bool proxy = false;
    for (const std::string& j : judges) proxy = proxy || j.rfind("proxy:", 0) == 0;
    nlohmann::json ratings = nlohmann::json::object();
    for (const auto& [name, r] : fit.ratings)
      ratings[name] = {
          {"elo", r.elo}, {"ci", {r.low, r.high}}, {"games", r.games}, {"wins", r.wins}, {"fixed", r.fixed}};
    board["criteria"][id] = {{"name", c.name},
                             {"judges", judges},
                             {"proxy", proxy},
                             {"games", games.size()},
                             {"regularised", fit.regularised},
                             {"notes", fit.notes},
                             {"ratings", ratings}};
  }
  return board;
}

std::string elo_board_markdown(const nlohmann::json& board) {
  std::string out;
  for (const auto& [id, c] : board["criteria"].items()) {
    std::string judges;
    for (const auto& j : c["judges"]) judges += (judges.empty() ? "" : ", ") + j.get<std::string>();
    out += "### Elo: " + c["name"].get<std::string>() + " (judge: " + judges +
           (c["proxy"].get<bool>() ? "; an automatic proxy, not a judge of quality" : "") + "; " +
           std::to_string(c["games"].get<int>()) + " games)\n\n";
    out += "| method | Elo | 95 % interval | games | wins |\n|---|---:|---:|---:|---:|\n";
    std::vector<std::pair<double, std::string>> order;
    for (const auto& [name, r] : c["ratings"].items()) order.push_back({-r["elo"].get<double>(), name});
    std::sort(order.begin(), order.end());
    for (const auto& [minus_elo, name] : order) {
      const nlohmann::json& r = c["ratings"][name];
      out += "| " + name + (r["fixed"].get<bool>() ? " (fixed)" : "") + " | " + fixed_text(-minus_elo, 3) + " | [" +
             fixed_text(r["ci"][0].get<double>(), 1) + ", " + fixed_text(r["ci"][1].get<double>(), 1) + "] | " +
             std::to_string(r["games"].get<int>()) + " | " + fixed_text(r["wins"].get<double>(), 1) + " |\n";
    }
    for (const auto& n : c["notes"]) out += "\n- " + n.get<std::string>();
    out += c["notes"].empty() ? "\n" : "\n\n";
  }
  return out;
}

}  // namespace atlas
