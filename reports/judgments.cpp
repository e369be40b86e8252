#include "reports/judgments.h"

#include <ctime>
#include <map>
#include <stdexcept>
#include <tuple>

#include "engine/io/append_lines.h"
#include "engine/io/json_text.h"
#include "reports/criteria.h"

namespace atlas {
namespace {

std::string text_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_string()) throw std::invalid_argument(std::string("no string '") + key + "'");
  return j[key].get<std::string>();
}

}  // namespace

std::string judgment_line(const Judgment& j) {
  nlohmann::ordered_json o;
  o["prompt"] = j.prompt;
  o["left"] = j.left;
  o["right"] = j.right;
  o["criterion"] = j.criterion;
  o["winner"] = j.winner;
  o["judge"] = j.judge;
  o["bundle"] = j.bundle;
  o["time"] = j.time;
  if (!j.rows.empty()) o["rows"] = j.rows;
  return json_text(o, -1);
}

Judgment parse_judgment(const std::string& line) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw std::invalid_argument("not a JSON object (a line cut off by a crash, or not a record)");
  Judgment r;
  r.prompt = text_field(j, "prompt");
  r.left = text_field(j, "left");
  r.right = text_field(j, "right");
  r.criterion = text_field(j, "criterion");
  r.winner = text_field(j, "winner");
  r.judge = text_field(j, "judge");
  r.bundle = j.contains("bundle") && j["bundle"].is_string() ? j["bundle"].get<std::string>() : "";
  r.time = j.contains("time") && j["time"].is_string() ? j["time"].get<std::string>() : "";
  r.rows = j.contains("rows") && j["rows"].is_string() ? j["rows"].get<std::string>() : "";
  criterion(r.criterion);
  if (r.winner != "left" && r.winner != "right" && r.winner != "tie")
    throw std::invalid_argument("winner '" + r.winner + "' is none of left, right, tie");
  if (r.prompt.empty() || r.left.empty() || r.right.empty() || r.judge.empty())
    throw std::invalid_argument("an empty prompt, side or judge");
  if (r.left == r.right) throw std::invalid_argument("left and right are both '" + r.left + "'");
  return r;
}

JudgmentsFile read_judgments(const std::string& path) {
  JudgmentsFile out;
  int cut = 0;
  const std::vector<std::string> lines = read_complete_lines(path, &cut);
  using Key = std::tuple<std::string, std::string, std::string, std::string, std::string>;
  std::map<Key, size_t> where;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const Judgment j = parse_judgment(lines[i]);
      const Key k{j.prompt, j.left, j.right, j.criterion, j.judge};
      const auto [it, fresh] = where.emplace(k, out.judgments.size());
      if (fresh)
        out.judgments.push_back(j);
      else
        out.judgments[it->second] = j;
    } catch (const std::exception& e) {
      out.rejected.push_back(path + ":" + std::to_string(i + 1) + ": " + e.what());
    }
  }
  if (cut) out.rejected.push_back(path + ":" + std::to_string(lines.size() + 1) + ": a cut-off last line (no newline)");
  return out;
}

void append_judgments(const std::string& path, const std::vector<Judgment>& js) {
  std::vector<std::string> lines;
  for (const Judgment& j : js) lines.push_back(judgment_line(j));
  append_lines(path, lines);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

nlohmann::json to_gpteval3d(const std::vector<Judgment>& js) {
  nlohmann::ordered_json doc = nlohmann::ordered_json::object();
  for (const Criterion& c : gpteval3d_criteria()) {
    nlohmann::ordered_json games = nlohmann::ordered_json::array();
    for (const Judgment& j : js) {
      if (j.criterion != c.id) continue;
      const int result = j.winner == "left" ? -1 : j.winner == "right" ? 1 : 0;
      games.push_back({{"m1", j.left}, {"m2", j.right}, {"result", result}});
    }
    if (!games.empty()) doc[std::to_string(gpteval3d_index(c))] = games;  // the key GPTEval3D's code reads
  }
  return nlohmann::json::parse(json_text(doc, -1));
}

std::vector<Judgment> from_gpteval3d(const nlohmann::json& doc, const std::string& judge, const std::string& source) {
  if (!doc.is_object()) throw std::invalid_argument(source + ": not GPTEval3D's judgment file (an object of criteria)");
  // Each key names one criterion in any of its three forms; an unknown key is an error, not dropped.
  std::vector<const nlohmann::json*> games_of(gpteval3d_criteria().size(), nullptr);
  std::vector<std::string> key_of(games_of.size());
  for (const auto& [key, games] : doc.items()) {
    int i = 0;
    try {
      i = gpteval3d_index(criterion_from_key(key));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": " + e.what());
    }
    if (games_of[static_cast<size_t>(i)] != nullptr)
      throw std::invalid_argument(source + ": keys '" + key_of[static_cast<size_t>(i)] + "' and '" + key +
                                  "' name the same criterion");
    games_of[static_cast<size_t>(i)] = &games;
    key_of[static_cast<size_t>(i)] = key;
  }
  std::vector<Judgment> out;
  for (size_t i = 0; i < games_of.size(); ++i) {  // GPTEval3D's order, whatever the file's
    if (games_of[i] == nullptr) continue;
    const Criterion& c = gpteval3d_criteria()[i];
    const nlohmann::json& games = *games_of[i];
    if (!games.is_array())
      throw std::invalid_argument(source + ": criterion '" + key_of[i] + "' is not a list of games");
    for (size_t k = 0; k < games.size(); ++k) {
      const nlohmann::json& g = games[k];
      const std::string where = source + ": " + key_of[i] + "[" + std::to_string(k) + "]";
      if (!g.is_object() || !g.contains("m1") || !g["m1"].is_string() || !g.contains("m2") || !g["m2"].is_string() ||
          !g.contains("result") || !g["result"].is_number_integer())
        throw std::invalid_argument(where + ": needs string m1, m2 and integer result");
      const int result = g["result"].get<int>();
      if (result < -1 || result > 1)
        throw std::invalid_argument(where + ": result " + std::to_string(result) + " is not -1, 0 or 1");
      Judgment j;
      j.prompt = "gpteval3d-" + c.id + "-" + std::to_string(k);
      j.left = g["m1"].get<std::string>();
      j.right = g["m2"].get<std::string>();
      if (j.left == j.right) throw std::invalid_argument(where + ": m1 and m2 are both '" + j.left + "'");
      j.criterion = c.id;
      j.winner = result < 0 ? "left" : result > 0 ? "right" : "tie";
      j.judge = judge;
      out.push_back(j);
    }
  }
  return out;
}

}  // namespace atlas
