#include "reports/compare_runs.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "engine/io/json_text.h"
#include "engine/io/number_text.h"
#include "engine/io/read_json.h"

namespace atlas {
namespace {

struct Aggregate {
  size_t rows = 0, failed = 0;
  std::optional<double> trd, standing, success, dso_angle, dso_unstable;
};

std::optional<double> mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::map<std::string, Aggregate> aggregates(const StoreView& view) {
  std::map<std::string, std::vector<const ReportRow*>> groups;
  for (const ReportRow& r : view.rows) groups[row_label(r)].push_back(&r);
  std::map<std::string, Aggregate> out;
  for (const auto& [label, rows] : groups) {
    Aggregate a;
    std::vector<double> trd, standing, success, dso_angle, dso_unstable;
    for (const ReportRow* r : rows) {
      ++a.rows;
      if (!r->error.empty()) {
        ++a.failed;
        continue;
      }
      if (r->trd) trd.push_back(*r->trd);
      if (const auto s = stands(*r)) standing.push_back(*s ? 1 : 0);
      if (const auto s = success_at(*r, 0.02)) success.push_back(*s);
      if (r->dso_angle_deg) dso_angle.push_back(*r->dso_angle_deg);
      if (r->dso_unstable) dso_unstable.push_back(*r->dso_unstable ? 1 : 0);
    }
    a.dso_angle = mean(dso_angle);
    a.dso_unstable = mean(dso_unstable);
    a.trd = mean(trd);
    a.standing = mean(standing);
    a.success = mean(success);
    out[label] = a;
  }
  return out;
}

std::string delta(const std::optional<double>& a, const std::optional<double>& b, int digits) {
  if (!a || !b) return "-";
  char s[48];
  std::snprintf(s, sizeof s, "%+.*f", digits, *b - *a);
  return s;
}

}  // namespace

Gate load_gate(const std::string& path) {
  const nlohmann::json doc = read_json_object(path, "gate file");
  Gate g;
  const std::map<std::string, double*> numbers = {{"mean_trd_increase", &g.mean_trd_increase},
                                                  {"standing_share_decrease", &g.standing_share_decrease},
                                                  {"success_decrease", &g.success_decrease},
                                                  {"dso_mean_angle_increase", &g.dso_mean_angle_increase},
                                                  {"dso_unstable_share_increase", &g.dso_unstable_share_increase}};
  for (const auto& [key, value] : doc.items()) {
    if (key == "description" || key.rfind("_", 0) == 0) continue;  // documentation fields
    if (numbers.count(key)) {
      if (!value.is_number() || value.get<double>() < 0)
        throw std::invalid_argument(path + ": " + key + " must be a non-negative number");
      *numbers.at(key) = value.get<double>();
    } else if (key == "verdict_flips" || key == "new_failures" || key == "new_fallbacks") {
      if (!value.is_number_integer() || value.get<int>() < 0)
        throw std::invalid_argument(path + ": " + key + " must be a non-negative whole number");
      (key == "verdict_flips" ? g.verdict_flips : key == "new_failures" ? g.new_failures : g.new_fallbacks) =
          value.get<int>();
    } else {
      throw std::invalid_argument(path + ": unknown key '" + key + "'");
    }
  }
  return g;
}

RunComparison compare_runs(const StoreView& base, const StoreView& fresh, const Gate& gate) {
  RunComparison c;
  auto field = [](const StoreView& v, const char* a, const char* b = nullptr) {
    nlohmann::json j = v.run.value(a, nlohmann::json());
    if (b != nullptr) j = j.is_object() ? j.value(b, nlohmann::json()) : nlohmann::json();
    return j;
  };
  if (field(base, "suite", "sha256") != field(fresh, "suite", "sha256"))
    c.not_comparable.push_back("suite: sha256 " + json_text(field(base, "suite", "sha256"), -1) + " vs " +
                               json_text(field(fresh, "suite", "sha256"), -1) + " (different suite files)");
  for (const char* key : {"metric_parameters", "physics", "metrics"}) {
    const nlohmann::json a = field(base, key), b = field(fresh, key);
    if (a == b) continue;
    std::string what = std::string(key) + " differ";
    if (a.is_object() && b.is_object()) {
      std::set<std::string> keys;
      for (const auto& [k, v] : a.items()) keys.insert(k);
      for (const auto& [k, v] : b.items()) keys.insert(k);
      for (const std::string& k : keys)
        if (a.value(k, nlohmann::json()) != b.value(k, nlohmann::json()))
          what += "; " + k + ": " + json_text(a.value(k, nlohmann::json()), -1) + " vs " +
                  json_text(b.value(k, nlohmann::json()), -1);
    } else {
      what += ": " + json_text(a, -1) + " vs " + json_text(b, -1);
    }
    c.not_comparable.push_back(what);
  }
  if (!c.not_comparable.empty()) return c;

  const std::map<std::string, Aggregate> A = aggregates(base), B = aggregates(fresh);
  std::string t =
      "| source/method | rows | failed | mean TRD | delta | share standing | delta | success at 0.02 | delta | "
      "DSO mean angle | delta | DSO share unstable | delta |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [label, b] : B) {
    const auto it = A.find(label);
    if (it == A.end()) {
      t += "| " + label + " | " + std::to_string(b.rows) + " | " + std::to_string(b.failed) + " | " +
           fixed_text(b.trd, 4) + " | new | " + fixed_text(b.standing, 3) + " | new | " + fixed_text(b.success, 3) +
           " | new | " + fixed_text(b.dso_angle, 2) + " | new | " + fixed_text(b.dso_unstable, 3) + " | new |\n";
      continue;
    }
    const Aggregate& a = it->second;
    t += "| " + label + " | " + std::to_string(a.rows) + " -> " + std::to_string(b.rows) + " | " +
         std::to_string(a.failed) + " -> " + std::to_string(b.failed) + " | " + fixed_text(a.trd, 4) + " -> " +
         fixed_text(b.trd, 4) + " | " + delta(a.trd, b.trd, 4) + " | " + fixed_text(a.standing, 3) + " -> " +
         fixed_text(b.standing, 3) + " | " + delta(a.standing, b.standing, 3) + " | " + fixed_text(a.success, 3) +
         " -> " + fixed_text(b.success, 3) + " | " + delta(a.success, b.success, 3) + " | " +
         fixed_text(a.dso_angle, 2) + " -> " + fixed_text(b.dso_angle, 2) + " | " + delta(a.dso_angle, b.dso_angle, 2) +
         " | " + fixed_text(a.dso_unstable, 3) + " -> " + fixed_text(b.dso_unstable, 3) + " | " +
         delta(a.dso_unstable, b.dso_unstable, 3) + " |\n";
    // A rule of the gate is broken when the group got worse by more than its limit.
    auto rule = [&](const std::optional<double>& worse, double limit, const char* what, int digits,
                    const char* unit) {
      if (!worse || *worse <= limit + 1e-12) return;
      char why[256];
      std::snprintf(why, sizeof why, "%s: %s by %.*f%s (gate %.*f)", label.c_str(), what, digits, *worse, unit,
                    digits, limit);
      c.regressions.push_back(why);
    };
    auto rise = [](const std::optional<double>& from, const std::optional<double>& to) {
      return from && to ? std::optional<double>(*to - *from) : std::nullopt;
    };
    rule(rise(a.trd, b.trd), gate.mean_trd_increase, "mean TRD rose", 4, "");
    rule(rise(b.standing, a.standing), gate.standing_share_decrease, "share standing fell", 3, "");
    rule(rise(b.success, a.success), gate.success_decrease, "mean success at 0.02 fell", 3, "");
    rule(rise(a.dso_angle, b.dso_angle), gate.dso_mean_angle_increase, "the DSO protocol's mean angle rose", 2, " deg");
    rule(rise(a.dso_unstable, b.dso_unstable), gate.dso_unstable_share_increase,
         "the DSO protocol's share unstable rose", 3, "");
  }
  for (const auto& [label, a] : A)
    if (!B.count(label)) c.regressions.push_back(label + ": present in the base run, missing from the new one");
  c.table = t;

  std::map<std::string, const ReportRow*> old_rows;
  for (const ReportRow& r : base.rows) old_rows[row_label(r) + "/" + r.id] = &r;
  int new_failures = 0, new_fallbacks = 0;
  for (const ReportRow& r : fresh.rows) {
    const auto it = old_rows.find(row_label(r) + "/" + r.id);
    if (it == old_rows.end()) continue;
    const ReportRow& o = *it->second;
    if (r.authors_dt_unstable.value_or(false) && !o.authors_dt_unstable.value_or(false)) {
      ++new_fallbacks;
      c.flips.push_back({row_label(r), r.id,
                         "newly needs the stable-step fallback: the authors' step was flagged integration_unstable"});
    }
    if (!r.error.empty() && o.error.empty()) {
      ++new_failures;
      c.flips.push_back({row_label(r), r.id, "evaluated -> failed: " + r.error});
      continue;
    }
    if (stands(o).value_or(false) && !stands(r).value_or(false))
      c.flips.push_back(
          {row_label(r), r.id, "stands -> falls (TRD " + fixed_text(o.trd, 4) + " -> " + fixed_text(r.trd, 4) + ")"});
    const std::optional<double> so = success_at(o, 0.02), sn = success_at(r, 0.02);
    if (so && sn && *so >= 0.95 && *sn < 0.95)
      c.flips.push_back({row_label(r), r.id,
                         "success at 0.02 >= 0.95 -> below (" + fixed_text(so, 2) + " -> " + fixed_text(sn, 2) + ")"});
  }
  const int flips = static_cast<int>(c.flips.size()) - new_failures - new_fallbacks;
  if (flips > gate.verdict_flips)
    c.regressions.push_back(std::to_string(flips) + " verdicts flipped for the worse (gate " +
                            std::to_string(gate.verdict_flips) + ")");
  if (new_fallbacks > gate.new_fallbacks)
    c.regressions.push_back(std::to_string(new_fallbacks) + " rows newly needed the stable-step fallback (gate " +
                            std::to_string(gate.new_fallbacks) + ")");
  if (new_failures > gate.new_failures)
    c.regressions.push_back(std::to_string(new_failures) + " rows newly failed (gate " +
                            std::to_string(gate.new_failures) + ")");
  return c;
}

nlohmann::json store_summary(const StoreView& view) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ReportRow& r : view.rows) rows.push_back(row_record(r));
  return {{"summary_of", "an atlas-bench results store: run.json and each row's numbers, for `atlas-bench compare`"},
          {"run", view.run},
          {"rows", rows}};
}

}  // namespace atlas
