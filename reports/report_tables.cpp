#include "reports/report_tables.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "engine/io/number_text.h"
#include "reports/table_text.h"

namespace atlas {
namespace {

std::string with_ci(const std::optional<Estimate>& e, int digits) {
  if (!e) return "-";
  return fixed_text(e->mean, digits) + " [" + fixed_text(e->low, digits) + ", " + fixed_text(e->high, digits) + "]";
}

// An estimate's mean alone, or "-" without one.
std::string mean_only(const std::optional<Estimate>& e, int digits) { return e ? fixed_text(e->mean, digits) : "-"; }

std::string marked(const std::optional<Estimate>& e, int digits) {
  if (!e) return "-";
  std::string s = e->mean >= 0 ? "+" : "";
  s += fixed_text(e->mean, digits) + " [" + fixed_text(e->low, digits) + ", " + fixed_text(e->high, digits) + "]";
  return excludes_zero(*e) ? s + " *" : s;
}

bool any_clip(const ReportData& d) {
  for (const GroupSummary& g : d.groups)
    if (g.clip) return true;
  return false;
}

bool any_elo(const ReportData& d) {
  for (const GroupSummary& g : d.groups)
    if (g.elo) return true;
  return false;
}

// The union of phi_max values over groups, in increasing order.
std::vector<double> all_phi(const ReportData& d) {
  std::set<double> s;
  for (const GroupSummary& g : d.groups) s.insert(g.phi_max.begin(), g.phi_max.end());
  return {s.begin(), s.end()};
}

std::optional<Estimate> curve_at(const GroupSummary& g, double phi) {
  for (size_t k = 0; k < g.phi_max.size() && k < g.success_curve.size(); ++k)
    if (g.phi_max[k] == phi) return g.success_curve[k];
  return std::nullopt;
}

/// How the run judged a perturbation trial, from run.json's metric parameters.
std::string success_rule_text(const ReportData& d) {
  const nlohmann::json& run = d.store.run;
  const nlohmann::json* p = nullptr;
  if (run.contains("metric_parameters") && run["metric_parameters"].contains("perturbation"))
    p = &run["metric_parameters"]["perturbation"];
  const std::string rule = p != nullptr && p->contains("success_rule") && (*p)["success_rule"].is_string()
                               ? (*p)["success_rule"].get<std::string>()
                               : "tilted-all";
  return "the top within 3 % of its reference height, rule " + rule + " (docs/commands.md: the success rule)";
}

/// Issue 17's measure of a refinement, per refined source and method: of the prompts whose
/// baseline row falls (TRD >= 0.02, or not standable as placed), how many have a refined row with
/// TRD < 0.02, success >= 0.95 at phi_max = 0.02 and Chamfer <= 1 % of the diagonal. When the
/// suite gives its entries a "kind" (run.json's "kinds"), each group is counted per kind too.
struct TargetCount {
  std::string label;
  int fallers = 0, all = 0, trd_ok = 0, success_ok = 0, chamfer_ok = 0;
  int unchanged = 0;  ///< fallers the method returned as they came
  std::string missed;  ///< the prompts that miss a target
};

std::vector<TargetCount> refinement_target_counts(const ReportData& d) {
  std::map<std::string, const ReportRow*> baseline;  // "source/id" -> the baseline row
  for (const ReportRow& r : d.store.rows)
    if (r.method == "baseline" && r.error.empty()) baseline[r.source + "/" + r.id] = &r;
  std::map<std::string, std::string> kind_of;  // prompt id -> kind
  std::set<std::string> kinds;
  if (d.store.run.contains("kinds") && d.store.run["kinds"].is_object())
    for (const auto& [id, k] : d.store.run["kinds"].items())
      if (k.is_string()) kinds.insert(kind_of[id] = k.get<std::string>());
  // The count of group g over the prompts of `kind` (empty: every prompt).
  auto count = [&](const GroupSummary& g, const std::string& kind) {
    TargetCount t;
    t.label = kind.empty() ? g.label : g.label + " (kind " + kind + ")";
    for (const ReportRow& r : d.store.rows) {
      if (r.source != g.source || r.method != g.method) continue;
      if (!kind.empty() && (kind_of.count(r.id) == 0 || kind_of.at(r.id) != kind)) continue;
      const auto b = baseline.find(r.source + "/" + r.id);
      if (b == baseline.end() || !b->second->trd) continue;
      if (d.stands_as_placed(*b->second->trd, b->second->standable_static.value_or(true))) continue;
      ++t.fallers;
      const std::optional<double> success = success_at(r, d.phi_table1);
      const bool a = r.error.empty() && r.trd && *r.trd < d.standing_trd;
      const bool s = r.error.empty() && success && *success >= 0.95;
      const bool c = r.error.empty() && r.chamfer_pct && *r.chamfer_pct <= 1.0;
      t.trd_ok += a;
      t.success_ok += s;
      t.chamfer_ok += c;
      t.unchanged += r.error.empty() && r.refined && !(r.hausdorff_pct && *r.hausdorff_pct > 1e-7);
      if (a && s && c)
        ++t.all;
      else
        t.missed += (t.missed.empty() ? "" : ", ") + r.id;
    }
    return t;
  };
  std::vector<TargetCount> out;
  for (const GroupSummary& g : d.groups) {
    if (g.method == "baseline") continue;
    const TargetCount all = count(g, "");
    if (all.fallers == 0) continue;
    out.push_back(all);
    for (const std::string& kind : kinds) {
      const TargetCount k = count(g, kind);
      if (k.fallers > 0) out.push_back(k);
    }
  }
  return out;
}

ReportTable refinement_targets(const ReportData& d) {
  ReportTable t{
      "Refinement targets: fallers meeting TRD < 0.02, success >= 0.95 at phi_max = 0.02 and Chamfer <= 1 % of the "
      "diagonal",
      {"source/method", "fallers", "meet all three", "share", "TRD < 0.02", "success >= 0.95", "Chamfer <= 1 %",
       "returned unchanged", "not met"},
      {},
      "A faller: its baseline row does not stand as placed, i.e. has TRD >= 0.02 or is not statically standable "
      "(docs/protocol.md \u00a73.8, the definition the methods' early exits use). 'returned unchanged': fallers the "
      "method gave back as they came. 'not met' lists the prompts that miss a target. "
      "'(kind K)': the prompts the suite marks with that kind.",
      {}};
  for (const TargetCount& c : refinement_target_counts(d))
    t.rows.push_back({c.label, std::to_string(c.fallers), std::to_string(c.all),
                      fixed_text(double(c.all) / c.fallers, 2), std::to_string(c.trd_ok), std::to_string(c.success_ok),
                      std::to_string(c.chamfer_ok), std::to_string(c.unchanged), c.missed.empty() ? "-" : c.missed});
  return t;
}

}  // namespace

// The share of `angles` above each threshold 1, 2, ..., 90 degrees (the DSO curve).
std::vector<double> share_above(const std::vector<double>& angles) {
  std::vector<double> out;
  for (int t = 1; t <= 90; ++t) {
    size_t above = 0;
    for (double a : angles) above += a > t ? 1 : 0;
    out.push_back(angles.empty() ? 0.0 : double(above) / double(angles.size()));
  }
  return out;
}

// The volume change of a group: mean and median, "-" without refined rows.
std::string volume_cell(const GroupSummary& g) {
  if (!g.volume_change_pct) return "-";
  return fixed_text(g.volume_change_pct->mean, 2) + "; " + fixed_text(g.volume_change_median, 2);
}

// The note on how the volume change is read, naming how many rows were read against their box.
std::string volume_note(const ReportData& d) {
  size_t box = 0;
  for (const GroupSummary& g : d.groups) box += g.volume_against_box;
  std::string note =
      " Volume change: of the input's own volume, or of its bounding box's for a shape whose own volume is under "
      "1 % of the box's (thin or open shapes, where a small change is thousands of percent of its own)";
  return note + (box > 0 ? ": " + std::to_string(box) + (box == 1 ? " row." : " rows.") : "; no row here.");
}

// The footnote on rows that needed the stable-step fallback, or "" when none did.
std::string stable_step_note(const ReportData& d) {
  std::string ids;
  size_t n = 0;
  for (const GroupSummary& g : d.groups)
    for (const std::string& id : g.stable_step_ids) {
      ids += (n++ ? ", " : "") + g.label + "/" + id;
    }
  if (n == 0) return "";
  return " \u2020 " + std::to_string(n) + (n == 1 ? " row" : " rows") + " (" + ids +
         ") ran at the body's stable step: the authors' 1 ms step was flagged integration_unstable for it, and "
         "their run of such a body has no verdict to reproduce (docs/protocol.md \u00a72.9).";
}

// The DSO protocol's table (DSO, evaluation/evaluate_stability.py): mean angle and share unstable.
ReportTable dso_table(const ReportData& d) {
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%g", d.dso_threshold_deg);
  ReportTable t{"DSO protocol: rotation at equilibrium after 10 s (95 % bootstrap intervals over prompts)",
                {"source/method", "rows with an angle", "mean angle (deg)",
                 std::string("% unstable (angle > ") + threshold + " deg)", "delta mean angle", "delta % unstable"},
                {},
                "DSO's two numbers: the mean of 2 acos(w) of the final orientation (yaw included) and the share "
                "above the threshold, as in DSO's evaluate_stability.py; the deltas are paired over prompts against "
                "the baseline of the same source (* marks an interval that excludes 0). The figure "
                "fig_dso_threshold shows the share unstable for every threshold from 1 to 90 degrees.",
                {}};
  auto percent = [](std::optional<Estimate> e) {
    if (e) e = Estimate{100 * e->mean, 100 * e->low, 100 * e->high, e->n};
    return e;
  };
  for (const GroupSummary& g : d.groups) {
    if (!g.dso_angle) continue;
    const BaselineDifference* c = nullptr;
    for (const BaselineDifference& x : d.comparisons)
      if (x.label == g.label) c = &x;
    t.rows.push_back({g.label, std::to_string(g.dso_angle->n), with_ci(g.dso_angle, 1),
                      with_ci(percent(g.dso_unstable), 1), c != nullptr ? marked(c->dso_angle, 1) : "-",
                      c != nullptr ? marked(percent(c->dso_unstable), 1) : "-"});
  }
  return t;
}

std::vector<ReportTable> report_tables(const ReportData& d) {
  using Table = ReportTable;
  std::vector<Table> out;
  const char phi_text[] = "0.02";
  Table t1{"Table 1: stability and fidelity per source and method (95 % bootstrap intervals over prompts, " +
               std::to_string(d.bootstrap.resamples) + " resamples, seed " + std::to_string(d.bootstrap.seed) + ")",
           {"source/method", "rows", "failed", "mean TRD", "share standing (TRD <= 0.1)",
            std::string("mean success at phi_max = ") + phi_text},
           {},
           "TRD: Atlas3D eq. (8), lower is better; success: " + success_rule_text(d) + ".",
           {}};
  const bool clip = any_clip(d), elo = any_elo(d);
  if (clip) t1.header.push_back("CLIP");
  if (!clip) {  // the suite asked for CLIP but could not score: say why, and how to get a model
    std::string status;
    for (const ReportRow& r : d.store.rows)
      if (!r.clip_status.empty() && r.clip_status != "scored") status = r.clip_status;
    if (status == "not configured")
      t1.note +=
          " CLIP: not configured (no model named): export openai/clip-vit-large-patch14-336 to ONNX as "
          "scripts/export_clip.md says, then set metric_params.clip.model in the suite or pass --clip-model.";
    else if (status == "not built")
      t1.note += " CLIP: not built (this build has no ONNX Runtime): run scripts/setup.sh, then rebuild.";
  }
  if (elo) t1.header.push_back(d.elo_header);
  // Fidelity beside stability: what each refinement cost (the cost table below has more).
  bool refined = false;
  for (const GroupSummary& g : d.groups) refined = refined || g.chamfer_pct.has_value();
  if (refined)
    for (const char* h : {"Chamfer % of diagonal", "Hausdorff % of diagonal", "volume change % (mean; median)"})
      t1.header.push_back(h);
  for (const GroupSummary& g : d.groups) {
    const std::string rows = std::to_string(g.rows) + (g.stable_step_ids.empty() ? "" : " (" +
                             std::to_string(g.stable_step_ids.size()) + "\u2020)");
    std::vector<std::string> row = {g.label,           rows, std::to_string(g.failed),
                                    with_ci(g.trd, 3), with_ci(g.standing, 2), with_ci(g.success, 2)};
    if (clip) row.push_back(with_ci(g.clip, 3));
    if (elo) row.push_back(with_ci(g.elo, 1));
    if (refined) {
      row.push_back(with_ci(g.chamfer_pct, 2));
      row.push_back(with_ci(g.hausdorff_pct, 2));
      row.push_back(volume_cell(g));
    }
    t1.rows.push_back(row);
  }
  if (refined)
    t1.note += " Fidelity: means over each refinement's rows, against its input (the baseline changes nothing)." +
               volume_note(d);
  t1.note += stable_step_note(d);
  out.push_back(t1);
  if (!d.comparisons.empty()) {
    Table tc{"Differences against the baseline (paired over prompts; * marks an interval that excludes 0)",
             {"source/method", "against", "prompts", "delta mean TRD", "delta share standing",
              std::string("delta success at ") + phi_text},
             {},
             "",
             {}};
    for (const BaselineDifference& c : d.comparisons)
      tc.rows.push_back({c.label, c.baseline, std::to_string(c.pairs), marked(c.trd, 3), marked(c.standing, 2),
                         marked(c.success, 2)});
    out.push_back(tc);
  }
  const std::vector<double> phis = all_phi(d);
  if (!phis.empty()) {
    Table t2{"Table 2: success rate per phi_max (rad), mean over prompts", {"source/method"}, {}, "", {}};
    for (double phi : phis) t2.header.push_back(fixed_text(phi, 2));
    for (const GroupSummary& g : d.groups) {
      if (g.phi_max.empty()) continue;
      std::vector<std::string> row = {g.label};
      for (double phi : phis) {
        const std::optional<Estimate> e = curve_at(g, phi);
        row.push_back(mean_only(e, 2));
      }
      t2.rows.push_back(row);
    }
    out.push_back(t2);
  }
  Table cost{"Refinement cost (means over refined rows)",
             {"source/method", "Chamfer % of diagonal", "Hausdorff % of diagonal", "volume change % (mean; median)",
              "iterations",
              "seconds", "changed rows", "Chamfer % over changed rows", "F-score (DSO)", "Chamfer (DSO)"},
             {},
             "'changed rows': rows whose mesh differs from the input (a row returned as is counts 0 in the means "
             "to the left); 'Chamfer % over changed rows' is the mean over those rows only. F-score and Chamfer (DSO): "
             "DSO's evaluate_geometry.py measures of the refined mesh against its input, each scaled to a unit "
             "bounding box, 10,000 samples a side, point-to-point ICP, F-score at tau = 0.05 (higher is better), "
             "Chamfer the mean of the two mean nearest-sample distances." +
                 volume_note(d),
             {}};
  for (const GroupSummary& g : d.groups) {
    if (!g.chamfer_pct) continue;
    cost.rows.push_back({g.label, with_ci(g.chamfer_pct, 2), with_ci(g.hausdorff_pct, 2),
                         volume_cell(g), mean_only(g.iterations, 0), mean_only(g.seconds, 1),
                         std::to_string(g.changed) + " of " + std::to_string(g.rows - g.failed),
                         with_ci(g.chamfer_changed_pct, 2), with_ci(g.fscore_dso, 3), with_ci(g.chamfer_dso, 4)});
  }
  if (!cost.rows.empty()) out.push_back(cost);
  const Table targets = refinement_targets(d);
  if (!targets.rows.empty()) out.push_back(targets);
  const Table dso = dso_table(d);
  if (!dso.rows.empty()) out.push_back(dso);
  // Per prompt: the baseline against each refined method of the same source.
  std::map<std::string, std::map<std::string, const ReportRow*>> by_prompt;  // "source/id" -> method -> row
  std::vector<std::string> refined_methods;
  for (const GroupSummary& g : d.groups)
    if (g.method != "baseline" &&
        std::find(refined_methods.begin(), refined_methods.end(), g.method) == refined_methods.end())
      refined_methods.push_back(g.method);
  for (const ReportRow& r : d.store.rows) by_prompt[r.source + "/" + r.id][r.method] = &r;
  Table per{"Per prompt: baseline -> refined (TRD; success at phi_max = 0.02; Chamfer % of diagonal; CLIP when scored)",
            {"source/prompt id", "prompt"},
            {},
            "",
            {}};
  for (const std::string& m : refined_methods) {
    per.header.push_back("TRD " + m);
    per.header.push_back("success " + m);
    per.header.push_back("Chamfer % " + m);
    if (any_clip(d)) per.header.push_back("CLIP " + m);
  }
  if (refined_methods.empty()) per.header.push_back("TRD");
  if (refined_methods.empty() && any_clip(d)) per.header.push_back("CLIP");
  bool any_fallback = false;
  for (const auto& [key, methods] : by_prompt) {
    bool fell_back = false;
    for (const auto& [m, r] : methods) fell_back = fell_back || r->authors_dt_unstable.value_or(false);
    any_fallback = any_fallback || fell_back;
    std::vector<std::string> row = {fell_back ? key + " \u2020" : key};
    const ReportRow* base = methods.count("baseline") ? methods.at("baseline") : nullptr;
    per.links.push_back(base != nullptr ? base->record : methods.begin()->second->record);
    row.push_back(methods.begin()->second->prompt);
    auto cell = [](const ReportRow* r, const std::function<std::optional<double>(const ReportRow&)>& get, int digits) {
      if (r == nullptr) return std::string("-");
      if (!r->error.empty()) return std::string("error");
      return fixed_text(get(*r), digits);
    };
    const auto trd_of = [](const ReportRow& r) { return r.trd; };
    const auto success_of = [&](const ReportRow& r) { return success_at(r, d.phi_table1); };
    const auto clip_of = [](const ReportRow& r) { return r.clip; };
    if (refined_methods.empty()) row.push_back(cell(base, trd_of, 3));
    if (refined_methods.empty() && any_clip(d)) row.push_back(cell(base, clip_of, 3));
    for (const std::string& m : refined_methods) {
      const ReportRow* after = methods.count(m) ? methods.at(m) : nullptr;
      row.push_back(cell(base, trd_of, 3) + " -> " + cell(after, trd_of, 3));
      row.push_back(cell(base, success_of, 2) + " -> " + cell(after, success_of, 2));
      row.push_back(cell(
          after, [](const ReportRow& r) { return r.chamfer_pct; }, 2));
      if (any_clip(d)) row.push_back(cell(base, clip_of, 3) + " -> " + cell(after, clip_of, 3));
    }
    per.rows.push_back(row);
  }
  if (any_fallback) per.note = stable_step_note(d).substr(1);
  out.push_back(per);
  if (d.trials) {  // the paper's appendix tallies, when the suite named a CSV of real-world trials
    const TallyTable t = tally_table(*d.trials);
    out.push_back(
        {"Real-world trials: success rate per figure and method (the run's tally.csv)", t.header, t.rows, t.note, {}});
  }
  return out;
}

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::string tables_markdown(const ReportData& d) {
  std::ostringstream out;
  out << "# " << d.store.run.value("suite", nlohmann::json::object()).value("name", std::string("run")) << "\n\n";
  for (const ReportTable& t : report_tables(d)) {
    out << "## " << t.title << "\n\n|";
    for (const std::string& h : t.header) out << " " << markdown_cell(h) << " |";
    out << "\n|";
    for (size_t k = 0; k < t.header.size(); ++k) out << (k == 0 ? "---|" : "---:|");
    out << "\n";
    for (const auto& row : t.rows) {
      out << "|";
      for (const std::string& c : row) out << " " << markdown_cell(c) << " |";
      out << "\n";
    }
    if (!t.note.empty()) out << "\n" << t.note << "\n";
    out << "\n";
  }
  return out.str();
}

std::string tables_latex(const ReportData& d) {
  std::ostringstream out;
  out << "% atlas-bench report tables; needs \\usepackage{booktabs}\n";
  for (const ReportTable& t : report_tables(d)) {
    out << "\\begin{table}[t]\n\\centering\n\\caption{" << latex_escape(t.title) << "}\n\\begin{tabular}{l";
    for (size_t k = 1; k < t.header.size(); ++k) out << "r";
    out << "}\n\\toprule\n";
    for (size_t k = 0; k < t.header.size(); ++k) out << (k ? " & " : "") << latex_escape(t.header[k]);
    out << " \\\\\n\\midrule\n";
    for (const auto& row : t.rows) {
      for (size_t k = 0; k < row.size(); ++k) out << (k ? " & " : "") << latex_escape(row[k]);
      out << " \\\\\n";
    }
    out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n\n";
  }
  return out.str();
}

std::string tables_csv(const ReportData& d) {
  std::ostringstream out;
  out << "table,group,prompt,column,value,ci_low,ci_high,n\n";
  auto put = [&](const std::string& table, const std::string& group, const std::string& prompt,
                 const std::string& column, const std::optional<Estimate>& e) {
    if (!e) return;
    out << table << "," << csv_cell(group) << "," << csv_cell(prompt) << "," << column << "," << fixed_text(e->mean, 6)
        << "," << fixed_text(e->low, 6) << "," << fixed_text(e->high, 6) << "," << e->n << "\n";
  };
  for (const GroupSummary& g : d.groups) {
    put("table1", g.label, "", "mean_trd", g.trd);
    put("table1", g.label, "", "share_standing", g.standing);
    put("table1", g.label, "", "mean_success_0.02", g.success);
    put("table1", g.label, "", "clip", g.clip);
    put("table1", g.label, "", "elo", g.elo);
    for (size_t k = 0; k < g.phi_max.size() && k < g.success_curve.size(); ++k)
      put("table2", g.label, "", "success_" + fixed_text(g.phi_max[k], 3), g.success_curve[k]);
    put("cost", g.label, "", "chamfer_pct", g.chamfer_pct);
    put("cost", g.label, "", "hausdorff_pct", g.hausdorff_pct);
    put("cost", g.label, "", "volume_change_pct", g.volume_change_pct);
    if (g.volume_change_median)
      put("cost", g.label, "", "volume_change_pct_median",
          Estimate{*g.volume_change_median, *g.volume_change_median, *g.volume_change_median, g.rows - g.failed});
    const double box = double(g.volume_against_box);
    put("cost", g.label, "", "volume_against_box_rows", Estimate{box, box, box, g.rows - g.failed});
    put("cost", g.label, "", "iterations", g.iterations);
    put("cost", g.label, "", "seconds", g.seconds);
    put("cost", g.label, "", "changed_rows",
        Estimate{double(g.changed), double(g.changed), double(g.changed), g.rows - g.failed});
    put("cost", g.label, "", "chamfer_changed_pct", g.chamfer_changed_pct);
    put("cost", g.label, "", "fscore_dso", g.fscore_dso);
    put("cost", g.label, "", "chamfer_dso", g.chamfer_dso);
    put("dso", g.label, "", "mean_angle_deg", g.dso_angle);
    put("dso", g.label, "", "share_unstable", g.dso_unstable);
    const double k = double(g.stable_step_ids.size());
    put("table1", g.label, "", "stable_step_rows", Estimate{k, k, k, g.rows});
  }
  for (const TargetCount& c : refinement_target_counts(d)) {
    auto count = [](int n) { return std::optional<Estimate>(Estimate{double(n), double(n), double(n), 1}); };
    put("targets", c.label, "", "fallers", count(c.fallers));
    put("targets", c.label, "", "meet_all", count(c.all));
    put("targets", c.label, "", "returned_unchanged", count(c.unchanged));
    const double share = double(c.all) / c.fallers;
    put("targets", c.label, "", "share", Estimate{share, share, share, size_t(c.fallers)});
  }
  for (const BaselineDifference& c : d.comparisons) {
    put("difference", c.label + " - " + c.baseline, "", "delta_mean_trd", c.trd);
    put("difference", c.label + " - " + c.baseline, "", "delta_share_standing", c.standing);
    put("difference", c.label + " - " + c.baseline, "", "delta_success_0.02", c.success);
    put("difference", c.label + " - " + c.baseline, "", "delta_dso_mean_angle_deg", c.dso_angle);
    put("difference", c.label + " - " + c.baseline, "", "delta_dso_share_unstable", c.dso_unstable);
  }
  for (const ReportRow& r : d.store.rows) {
    auto one = [](const std::optional<double>& v) {
      return v ? std::optional<Estimate>(Estimate{*v, *v, *v, 1}) : std::nullopt;
    };
    put("per_prompt", row_label(r), r.id, "trd", one(r.trd));
    put("per_prompt", row_label(r), r.id, "success_0.02", one(success_at(r, d.phi_table1)));
    put("per_prompt", row_label(r), r.id, "chamfer_pct", one(r.chamfer_pct));
    put("per_prompt", row_label(r), r.id, "clip", one(r.clip));
  }
  if (d.trials) {  // group: the method; prompt: the figure ("Overall" pools the figures); fractions
    auto count = [](const SuccessCount& c) {
      return std::optional<Estimate>(Estimate{c.rate, c.low, c.high, size_t(c.trials)});
    };
    const TrialTally& t = *d.trials;
    for (const std::string& f : t.figures)
      for (const std::string& m : t.methods)
        if (const auto it = t.cells.find({f, m}); it != t.cells.end())
          put("real_world", m, f, "success_rate", count(it->second));
    for (size_t m = 0; m < t.methods.size(); ++m)
      put("real_world", t.methods[m], "Overall", "success_rate", count(t.overall[m]));
  }
  return out.str();
}

nlohmann::json figure_summary(const ReportData& d) {
  nlohmann::json curves = nlohmann::json::array(), pairs = nlohmann::json::array(), trds = nlohmann::json::array();
  nlohmann::json dso = nlohmann::json::array();
  for (const GroupSummary& g : d.groups) {
    if (!g.phi_max.empty() && g.success_curve.size() == g.phi_max.size()) {
      nlohmann::json c = {{"label", g.label}, {"phi_max", g.phi_max}, {"n", g.success ? g.success->n : 0}};
      for (const Estimate& e : g.success_curve) {
        c["success_rate"].push_back(e.mean);
        c["ci_low"].push_back(e.low);
        c["ci_high"].push_back(e.high);
      }
      curves.push_back(c);
    }
    nlohmann::json values = nlohmann::json::array();
    for (const ReportRow& r : d.store.rows)
      if (row_label(r) == g.label && r.error.empty() && r.trd) values.push_back(*r.trd);
    trds.push_back({{"label", g.label}, {"trd", values}});
    if (!g.dso_angles.empty()) {
      auto est = [](const std::optional<Estimate>& e) {
        return e ? nlohmann::json{{"mean", e->mean}, {"ci_low", e->low}, {"ci_high", e->high}, {"n", e->n}}
                 : nlohmann::json(nullptr);
      };
      nlohmann::json thresholds = nlohmann::json::array();
      for (int t = 1; t <= 90; ++t) thresholds.push_back(t);
      dso.push_back({{"label", g.label},
                     {"mean_angle_deg", est(g.dso_angle)},
                     {"share_unstable", est(g.dso_unstable)},
                     {"threshold_deg", thresholds},
                     {"share_above", share_above(g.dso_angles)}});
    }
  }
  for (const BaselineDifference& c : d.comparisons) {
    std::map<std::string, double> base;
    for (const ReportRow& r : d.store.rows)
      if (row_label(r) == c.baseline && r.error.empty() && r.trd) base[r.id] = *r.trd;
    nlohmann::json p = {{"label", c.label},
                        {"before", nlohmann::json::array()},
                        {"after", nlohmann::json::array()},
                        {"ids", nlohmann::json::array()}};
    for (const ReportRow& r : d.store.rows)
      if (row_label(r) == c.label && r.error.empty() && r.trd && base.count(r.id)) {
        p["before"].push_back(base[r.id]);
        p["after"].push_back(*r.trd);
        p["ids"].push_back(r.id);
      }
    pairs.push_back(p);
  }
  const nlohmann::json& run = d.store.run;
  return {{"run",
           {{"suite", run.value("suite", nlohmann::json::object()).value("name", std::string())},
            {"git_commit", run.value("git_commit", std::string())},
            {"version", run.value("version", std::string())}}},
          {"success_curves", curves},
          {"trd_pairs", pairs},
          {"trd_values", trds},
          {"dso", {{"threshold_deg", d.dso_threshold_deg}, {"groups", dso}}}};
}

}  // namespace atlas
