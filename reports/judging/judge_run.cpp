#include "reports/judging/judge_run.h"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <tuple>

#include "engine/io/append_lines.h"
#include "engine/io/json_text.h"
#include "engine/parallel/task_pool.h"
#include "reports/judging/external_judge.h"
#include "reports/judging/judge_plan.h"
#include "reports/judgments.h"
#include "reports/store_rows.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// The criterion each proxy speaks to: CLIP measures text alignment, the simulator plausibility.
std::string proxy_criterion(const std::string& proxy) {
  if (proxy == "clip") return "text-asset-alignment";
  if (proxy == "physics") return "3d-plausibility";
  throw std::invalid_argument("--judge: '" + proxy + "' is no automatic judge (clip or physics)");
}

// A proxy's verdict from the two rows' numbers: the higher value wins, equal ones tie.
std::string proxy_verdict(const std::string& proxy, const ReportRow& left, const ReportRow& right) {
  auto value = [&](const ReportRow& r) -> double {
    if (proxy == "clip") {
      if (!r.clip)
        throw JudgeFailure(row_label(r) + "/" + r.id + " has no CLIP score (clip_status: " +
                           (r.clip_status.empty() ? "the clip metric did not run" : r.clip_status) + ")");
      return *r.clip;
    }
    const std::optional<double> s = success_at(r, 0.02);
    if (!s)
      throw JudgeFailure(row_label(r) + "/" + r.id +
                         " has no perturbation success at phi_max = 0.02 (add the perturbation metric)");
    return *s;
  };
  const double a = value(left), b = value(right);
  if (std::abs(a - b) <= 1e-12) return "tie";
  return a > b ? "left" : "right";
}

}  // namespace

std::string judge_name(const JudgeRunSettings& s) {
  if (!s.name.empty()) return s.name;
  if (!s.command.empty()) {
    const std::string first = s.command.substr(0, s.command.find(' '));
    return "command:" + fs::path(first).filename().string();
  }
  return "proxy:" + s.proxy;
}

JudgeRunResult run_judge(const std::string& store, const JudgeRunSettings& s) {
  if (s.command.empty() == s.proxy.empty())
    throw std::invalid_argument("name one judge: --judge-command CMD or --judge clip|physics");
  if (!s.proxy.empty()) proxy_criterion(s.proxy);
  if (!(s.timeout_seconds > 0)) throw std::invalid_argument("--timeout must be positive");
  ::signal(SIGPIPE, SIG_IGN);  // a judge that exits before reading its input must not end this process
  JudgeRunResult result;
  result.judge = judge_name(s);
  const std::vector<nlohmann::json> bundles = read_bundles(store);
  result.bundles = int(bundles.size());
  const fs::path dir = fs::path(store) / "judging";
  const std::string judgments = (dir / "judgments.jsonl").string(), errors = (dir / "judge_errors.jsonl").string();
  // bundle, left, right, criterion, rows: a judgment of other pictures (results changed since) is
  // not done; one without rows (from before they were recorded) is, as elo keeps it
  std::set<std::tuple<std::string, std::string, std::string, std::string, std::string>> done;
  for (const Judgment& j : read_judgments(judgments).judgments)
    if (j.judge == result.judge) done.insert({j.bundle, j.left, j.right, j.criterion, j.rows});
  std::map<std::string, const ReportRow*> rows;  // "source/method/id" -> row (proxies read the records)
  StoreView view;
  if (!s.proxy.empty()) {
    view = read_store(store);
    for (const ReportRow& r : view.rows) rows[row_label(r) + "/" + r.id] = &r;
  }
  struct Pending {
    const nlohmann::json* bundle;
    std::vector<std::string> criteria;
  };
  std::vector<Pending> pending;
  for (const nlohmann::json& b : bundles) {
    std::vector<std::string> asked;
    if (!s.proxy.empty()) {
      asked.push_back(proxy_criterion(s.proxy));
    } else {
      for (const auto& c : b["criteria"]) asked.push_back(c["id"].get<std::string>());
    }
    bool all = true;
    for (const std::string& c : asked)
      all = all && (done.count({b["bundle"], b["left"], b["right"], c, b.value("rows", "")}) ||
                    done.count({b["bundle"], b["left"], b["right"], c, ""}));
    if (all) {
      ++result.already;
      continue;
    }
    pending.push_back({&b, asked});
  }
  std::mutex lock;
  parallel_for(pending.size(), [&](size_t k) {
    const nlohmann::json& b = *pending[k].bundle;
    const std::string name = b["bundle"].get<std::string>();
    try {
      std::map<std::string, std::string> verdicts;
      if (!s.proxy.empty()) {
        const std::string id = b["prompt_id"];
        const auto l = rows.find(b["left"].get<std::string>() + "/" + id),
                   r = rows.find(b["right"].get<std::string>() + "/" + id);
        if (l == rows.end() || r == rows.end()) throw JudgeFailure("the store has no record for one side");
        verdicts[pending[k].criteria[0]] = proxy_verdict(s.proxy, *l->second, *r->second);
      } else {
        nlohmann::json input = b;
        input["image_path"] = fs::absolute(dir / b["image"].get<std::string>()).string();
        input["criteria"] = nlohmann::json::array();
        for (const auto& c : b["criteria"])
          for (const std::string& id : pending[k].criteria)
            if (c["id"] == id) input["criteria"].push_back(c);
        verdicts = ask_external_judge(s.command, json_text(input, -1) + "\n", pending[k].criteria, s.timeout_seconds);
      }
      std::vector<Judgment> js;
      const std::string now = utc_now();
      for (const std::string& c : pending[k].criteria)
        js.push_back(
            {b["prompt_id"], b["left"], b["right"], c, verdicts.at(c), result.judge, name, now, b.value("rows", "")});
      append_judgments(judgments, js);
      std::lock_guard<std::mutex> g(lock);
      ++result.judged;
      if (s.progress) s.progress(result.judged + int(result.errors.size()), int(pending.size()), name, "");
    } catch (const std::exception& e) {
      nlohmann::ordered_json rec;
      rec["bundle"] = name;
      rec["judge"] = result.judge;
      rec["error"] = e.what();
      rec["time"] = utc_now();
      append_lines(errors, {json_text(rec, -1)});
      std::lock_guard<std::mutex> g(lock);
      result.errors.push_back(name + ": " + e.what());
      if (s.progress) s.progress(result.judged + int(result.errors.size()), int(pending.size()), name, e.what());
    }
  });
  std::sort(result.errors.begin(), result.errors.end());
  return result;
}

}  // namespace atlas
