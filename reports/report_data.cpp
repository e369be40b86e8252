#include "reports/report_data.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace atlas {
namespace {

// The values of `get` over rows, skipping rows without one.
template <class Get>
std::vector<double> values(const std::vector<const ReportRow*>& rows, Get get) {
  std::vector<double> out;
  for (const ReportRow* r : rows)
    if (const std::optional<double> v = get(*r)) out.push_back(*v);
  return out;
}

std::optional<double> dso_unstable_value(const ReportRow& r) {
  return r.dso_unstable ? std::optional<double>(*r.dso_unstable ? 1.0 : 0.0) : std::nullopt;
}

std::optional<double> standing_value(const ReportRow& r) {
  const std::optional<bool> s = stands(r);
  return s ? std::optional<double>(*s ? 1.0 : 0.0) : std::nullopt;
}

// The rating of `label` on `criterion` of an Elo board, as an estimate (n: its games).
std::optional<Estimate> board_rating(const nlohmann::json& board, const std::string& criterion,
                                     const std::string& label) {
  if (criterion.empty()) return std::nullopt;
  const nlohmann::json& ratings = board["criteria"][criterion]["ratings"];
  if (!ratings.contains(label)) return std::nullopt;
  const nlohmann::json& r = ratings[label];
  Estimate e;
  e.mean = r["elo"].get<double>();
  e.low = r["ci"][0].get<double>();
  e.high = r["ci"][1].get<double>();
  e.n = r["games"].get<size_t>();
  return e;
}

// Whether a refined row's mesh differs from its input: a Hausdorff distance above rounding (1e-9 of
// the diagonal; a mesh returned as is measures about 1e-15).
bool row_changed(const ReportRow& r) { return r.hausdorff_pct && *r.hausdorff_pct > 1e-7; }

int method_rank(const nlohmann::json& run, const std::string& method) {
  if (run.contains("method_order") && run["method_order"].is_array())
    for (size_t k = 0; k < run["method_order"].size(); ++k)
      if (run["method_order"][k] == method) return static_cast<int>(k);
  return 1000;
}

}  // namespace

ReportData report_data(StoreView store, const BootstrapSettings& boot, const std::string& elo_criterion) {
  ReportData d;
  d.bootstrap = boot;
  const nlohmann::json dso = store.run.contains("metric_parameters") && store.run["metric_parameters"].is_object()
                                 ? store.run["metric_parameters"].value("dso", nlohmann::json())
                                 : nlohmann::json();
  if (dso.is_object() && dso.contains("threshold_deg") && dso["threshold_deg"].is_number())
    d.dso_threshold_deg = dso["threshold_deg"].get<double>();
  if (store.run.contains("standing") && store.run["standing"].is_object() &&
      store.run["standing"].contains("trd_below") && store.run["standing"]["trd_below"].is_number())
    d.standing_trd = store.run["standing"]["trd_below"].get<double>();
  if (store.elo.is_object() && store.elo.contains("criteria") && !store.elo["criteria"].empty()) {
    const nlohmann::json& criteria = store.elo["criteria"];
    if (!elo_criterion.empty() && !criteria.contains(elo_criterion))
      throw std::invalid_argument(store.root + "/judging/elo.json: rates no criterion '" + elo_criterion + "'");
    d.elo_criterion = !elo_criterion.empty()         ? elo_criterion
                      : criteria.contains("overall") ? "overall"
                                                     : criteria.begin().key();
    const nlohmann::json& c = criteria[d.elo_criterion];
    std::string judges;
    for (const auto& j : c["judges"]) judges += (judges.empty() ? "" : ", ") + j.get<std::string>();
    d.elo_header = "Elo (" + c["name"].get<std::string>() + "; " + judges +
                   (c["proxy"].get<bool>() ? ", an automatic proxy" : "") + ")";
  }
  std::map<std::pair<std::string, std::string>, std::vector<const ReportRow*>> groups;
  for (const ReportRow& r : store.rows) groups[{r.source, r.method}].push_back(&r);
  std::vector<std::pair<std::string, std::string>> order;
  for (const auto& [key, rows] : groups) order.push_back(key);
  std::stable_sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return method_rank(store.run, a.second) < method_rank(store.run, b.second);
  });
  for (const auto& key : order) {
    const std::vector<const ReportRow*>& all = groups[key];
    std::vector<const ReportRow*> ok;
    for (const ReportRow* r : all)
      if (r->error.empty()) ok.push_back(r);
    GroupSummary g;
    g.source = key.first;
    g.method = key.second;
    g.label = key.first + "/" + key.second;
    g.rows = all.size();
    g.failed = all.size() - ok.size();
    g.trd = bootstrap_mean(values(ok, [](const ReportRow& r) { return r.trd; }), g.label + "/trd", boot);
    g.standing = bootstrap_mean(values(ok, standing_value), g.label + "/standing", boot);
    g.success = bootstrap_mean(values(ok, [&](const ReportRow& r) { return success_at(r, d.phi_table1); }),
                               g.label + "/success", boot);
    g.clip = bootstrap_mean(values(ok, [](const ReportRow& r) { return r.clip; }), g.label + "/clip", boot);
    g.elo = board_rating(store.elo, d.elo_criterion, g.label);
    for (const ReportRow* r : ok)
      if (!r->phi_max.empty()) {
        g.phi_max = r->phi_max;
        break;
      }
    for (double phi : g.phi_max)
      if (auto e = bootstrap_mean(values(ok, [&](const ReportRow& r) { return success_at(r, phi); }),
                                  g.label + "/curve/" + std::to_string(phi), boot))
        g.success_curve.push_back(*e);
    g.chamfer_pct =
        bootstrap_mean(values(ok, [](const ReportRow& r) { return r.chamfer_pct; }), g.label + "/chamfer", boot);
    g.hausdorff_pct =
        bootstrap_mean(values(ok, [](const ReportRow& r) { return r.hausdorff_pct; }), g.label + "/hausdorff", boot);
    g.volume_change_pct =
        bootstrap_mean(values(ok, [](const ReportRow& r) { return r.volume_change_pct; }), g.label + "/volume", boot);
    g.fscore_dso = bootstrap_mean(values(ok, [](const ReportRow& r) { return r.fscore_dso; }), g.label + "/fscore_dso",
                                  boot);
    g.chamfer_dso = bootstrap_mean(values(ok, [](const ReportRow& r) { return r.chamfer_dso; }),
                                   g.label + "/chamfer_dso", boot);
    std::vector<double> volumes = values(ok, [](const ReportRow& r) { return r.volume_change_pct; });
    if (!volumes.empty()) {
      std::sort(volumes.begin(), volumes.end());
      const size_t k = volumes.size() / 2;
      g.volume_change_median = volumes.size() % 2 ? volumes[k] : 0.5 * (volumes[k - 1] + volumes[k]);
    }
    for (const ReportRow* r : ok) g.volume_against_box += r->volume_against_box ? 1 : 0;
    std::vector<const ReportRow*> changed;
    for (const ReportRow* r : ok)
      if (row_changed(*r)) changed.push_back(r);
    g.changed = changed.size();
    g.chamfer_changed_pct = bootstrap_mean(values(changed, [](const ReportRow& r) { return r.chamfer_pct; }),
                                           g.label + "/chamfer_changed", boot);
    g.iterations =
        bootstrap_mean(values(ok, [](const ReportRow& r) { return r.iterations; }), g.label + "/iterations", boot);
    g.seconds =
        bootstrap_mean(values(ok, [](const ReportRow& r) { return r.refine_seconds; }), g.label + "/seconds", boot);
    const auto angle_of = [](const ReportRow& r) { return r.dso_angle_deg; };
    g.dso_angle = bootstrap_mean(values(ok, angle_of), g.label + "/dso_angle", boot);
    g.dso_unstable = bootstrap_mean(values(ok, dso_unstable_value), g.label + "/dso_unstable", boot);
    g.dso_angles = values(ok, angle_of);
    for (const ReportRow* r : all)
      if (r->authors_dt_unstable.value_or(false)) g.stable_step_ids.push_back(r->id);
    d.groups.push_back(std::move(g));
  }
  // Paired differences: each non-baseline method against the baseline of its source.
  for (const auto& key : order) {
    if (key.second == "baseline" || !groups.count({key.first, "baseline"})) continue;
    std::map<std::string, const ReportRow*> base;
    for (const ReportRow* r : groups[{key.first, "baseline"}])
      if (r->error.empty()) base[r->id] = r;
    BaselineDifference c;
    c.label = key.first + "/" + key.second;
    c.baseline = key.first + "/baseline";
    auto paired = [&](auto get, const char* what) {
      std::vector<double> a, b;
      for (const ReportRow* r : groups[key]) {
        if (!r->error.empty() || !base.count(r->id)) continue;
        const std::optional<double> x = get(*base[r->id]), y = get(*r);
        if (x && y) {
          a.push_back(*x);
          b.push_back(*y);
        }
      }
      c.pairs = std::max(c.pairs, a.size());
      return bootstrap_mean_difference(a, b, c.label + "/diff/" + what, boot);
    };
    c.trd = paired([](const ReportRow& r) { return r.trd; }, "trd");
    c.standing = paired(standing_value, "standing");
    c.success = paired([&](const ReportRow& r) { return success_at(r, d.phi_table1); }, "success");
    c.dso_angle = paired([](const ReportRow& r) { return r.dso_angle_deg; }, "dso_angle");
    c.dso_unstable = paired(dso_unstable_value, "dso_unstable");
    d.comparisons.push_back(std::move(c));
  }
  if (!store.tally_csv.empty()) d.trials = tally_trials(parse_trials(store.tally_csv, store.tally_path));
  d.store = std::move(store);
  return d;
}

}  // namespace atlas
