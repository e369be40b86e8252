#include "reports/judging/judgment_exchange.h"

#include <filesystem>
#include <map>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::string judgments_path(const std::string& store) {
  return (fs::path(store) / "judging" / "judgments.jsonl").string();
}

/// The records of `file` to import.
std::vector<Judgment> incoming(const std::string& file, bool gpteval3d, const std::string& judge,
                               std::vector<std::string>* rejected) {
  if (gpteval3d)
    return from_gpteval3d(read_json_file(file, "GPTEval3D judgment file"), judge.empty() ? "gpteval3d" : judge, file);
  const JudgmentsFile f = read_judgments(file);
  if (!f.rejected.empty()) {
    if (rejected != nullptr) *rejected = f.rejected;
    throw std::invalid_argument(file + ": " + std::to_string(f.rejected.size()) +
                                " lines are not judgment records; nothing imported");
  }
  return f.judgments;
}

}  // namespace

ImportResult import_judgments(const std::string& store, const std::string& file, bool gpteval3d,
                              const std::string& judge, std::vector<std::string>* rejected) {
  if (!fs::is_directory(fs::path(store) / "judging") && !fs::is_regular_file(fs::path(store) / "run.json"))
    throw std::invalid_argument(store + ": not a results store (no run.json)");
  if (!fs::is_regular_file(file)) throw std::invalid_argument(file + ": cannot open");
  const std::vector<Judgment> in = incoming(file, gpteval3d, judge, rejected);
  ImportResult r;
  r.read = in.size();
  r.into = judgments_path(store);
  // A record is the same when its prompt, sides, criterion and judge agree and so do its verdict
  // and the rows it judged.
  std::map<std::tuple<std::string, std::string, std::string, std::string, std::string>,
           std::pair<std::string, std::string>>
      have;
  for (const Judgment& j : read_judgments(r.into).judgments)
    have[{j.prompt, j.left, j.right, j.criterion, j.judge}] = {j.winner, j.rows};
  std::vector<Judgment> fresh;
  for (const Judgment& j : in) {
    const auto it = have.find({j.prompt, j.left, j.right, j.criterion, j.judge});
    if (it != have.end() && it->second == std::make_pair(j.winner, j.rows)) {
      ++r.already;
      continue;
    }
    fresh.push_back(j);
  }
  if (!fresh.empty()) append_judgments(r.into, fresh);
  r.added = fresh.size();
  return r;
}

std::vector<Judgment> store_judgments(const std::string& store, const std::string& judge) {
  std::vector<Judgment> out;
  for (const Judgment& j : read_judgments(judgments_path(store)).judgments)
    if (judge.empty() || j.judge == judge) out.push_back(j);
  return out;
}

size_t export_gpteval3d(const std::string& store, const std::string& out, const std::string& judge) {
  const std::vector<Judgment> js = store_judgments(store, judge);
  if (js.empty()) throw std::invalid_argument(store + ": no judgments to export");
  write_file_atomic(out, json_text(to_gpteval3d(js)) + "\n");
  return js.size();
}

}  // namespace atlas
