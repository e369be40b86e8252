// DSO's table beside Atlas3D's (mean angle, share unstable, paired differences, the threshold
// curve), the footnote on rows that needed the stable-step fallback, and `compare` gating on both.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "reports/compare_runs.h"
#include "reports/report_data.h"
#include "reports/report_tables.h"

namespace atlas {
namespace {

ReportRow dso_row(const std::string& id, const std::string& method, double angle, bool fell_back = false) {
  ReportRow r;
  r.id = id;
  r.source = "given";
  r.method = method;
  r.trd = 0.01;
  r.dso_angle_deg = angle;
  r.dso_unstable = angle > 20;
  r.authors_dt_unstable = fell_back;
  return r;
}

StoreView two_methods() {
  StoreView store;
  store.root = "store";
  store.run = {{"method_order", {"baseline", "atlas3d"}}, {"metric_parameters", {{"dso", {{"threshold_deg", 20.0}}}}}};
  store.rows = {dso_row("a", "baseline", 80), dso_row("b", "baseline", 30), dso_row("c", "baseline", 2),
                dso_row("d", "baseline", 1, true), dso_row("a", "atlas3d", 5), dso_row("b", "atlas3d", 25),
                dso_row("c", "atlas3d", 1),        dso_row("d", "atlas3d", 1, true)};
  return store;
}

const ReportTable* table_titled(const std::vector<ReportTable>& tables, const std::string& prefix) {
  for (const ReportTable& t : tables)
    if (t.title.rfind(prefix, 0) == 0) return &t;
  return nullptr;
}

TEST(DsoTable, MeansSharesAndPairedDifferences) {
  const ReportData d = report_data(two_methods(), BootstrapSettings{});
  ASSERT_EQ(d.groups.size(), 2u);
  const GroupSummary& base = d.groups[0];
  ASSERT_EQ(base.method, "baseline");
  ASSERT_TRUE(base.dso_angle && base.dso_unstable);
  EXPECT_NEAR(base.dso_angle->mean, (80 + 30 + 2 + 1) / 4.0, 1e-12);
  EXPECT_NEAR(base.dso_unstable->mean, 0.5, 1e-12);
  ASSERT_EQ(d.comparisons.size(), 1u);
  ASSERT_TRUE(d.comparisons[0].dso_angle && d.comparisons[0].dso_unstable);
  EXPECT_NEAR(d.comparisons[0].dso_angle->mean, ((5 - 80) + (25 - 30) + (1 - 2) + 0) / 4.0, 1e-12);
  EXPECT_NEAR(d.comparisons[0].dso_unstable->mean, -0.25, 1e-12);
  const std::vector<ReportTable> tables = report_tables(d);
  const ReportTable* t = table_titled(tables, "DSO protocol");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->header[3], "% unstable (angle > 20 deg)");
  EXPECT_EQ(t->rows[0][1], "4");
  EXPECT_EQ(t->rows[0][3].substr(0, 4), "50.0");
  EXPECT_EQ(t->rows[0][4], "-");  // the baseline against itself
  EXPECT_EQ(t->rows[1][3].substr(0, 4), "25.0");
  EXPECT_EQ(t->rows[1][5].substr(0, 5), "-25.0");
  // The threshold curve: the share above t for t = 1..90 (the baseline: 3 of 4 above 1, 2 above 20, 1 above 30).
  const nlohmann::json s = figure_summary(d);
  const nlohmann::json& curve = s["dso"]["groups"][0]["share_above"];
  ASSERT_EQ(curve.size(), 90u);
  EXPECT_DOUBLE_EQ(curve[0].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(curve[19].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(curve[29].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(curve[89].get<double>(), 0.0);
  EXPECT_EQ(s["dso"]["threshold_deg"].get<double>(), 20.0);
  // And the CSV carries both numbers.
  const std::string csv = tables_csv(d);
  EXPECT_NE(csv.find("dso,given/baseline,,share_unstable,0.500000"), std::string::npos) << csv;
}

TEST(DsoTable, RowsThatNeededTheFallbackAreCountedAndMarked) {
  const ReportData d = report_data(two_methods(), BootstrapSettings{});
  EXPECT_EQ(d.groups[0].stable_step_ids, std::vector<std::string>{"d"});
  const std::vector<ReportTable> tables = report_tables(d);
  const ReportTable* t1 = table_titled(tables, "Table 1");
  ASSERT_NE(t1, nullptr);
  EXPECT_EQ(t1->rows[0][1], "4 (1\u2020)");
  EXPECT_NE(t1->note.find("2 rows (given/baseline/d, given/atlas3d/d) ran at the body's stable step"),
            std::string::npos)
      << t1->note;
  const ReportTable* per = table_titled(tables, "Per prompt");
  ASSERT_NE(per, nullptr);
  const bool marked = std::any_of(per->rows.begin(), per->rows.end(),
                                  [](const std::vector<std::string>& r) { return r[0] == "given/d \u2020"; });
  EXPECT_TRUE(marked);
  EXPECT_FALSE(per->note.empty());
}

TEST(DsoTable, CompareFlagsARowThatNewlyNeedsTheFallbackAndGatesOnDso) {
  const StoreView base = two_methods();
  StoreView fresh = two_methods();
  fresh.rows[2].authors_dt_unstable = true;  // baseline/c now needs the fallback
  RunComparison c = compare_runs(base, fresh, Gate{});
  ASSERT_TRUE(c.not_comparable.empty());
  const bool flagged = std::any_of(c.flips.begin(), c.flips.end(), [](const VerdictFlip& f) {
    return f.id == "c" && f.what.find("stable-step fallback") != std::string::npos;
  });
  EXPECT_TRUE(flagged);
  EXPECT_EQ(c.regressions.size(), 1u);
  EXPECT_NE(c.regressions[0].find("1 rows newly needed the stable-step fallback"), std::string::npos);
  Gate lenient;
  lenient.new_fallbacks = 1;
  EXPECT_TRUE(compare_runs(base, fresh, lenient).regressions.empty());
  // A row whose DSO angle rose past the threshold: the share unstable and the mean angle rose.
  StoreView worse = two_methods();
  worse.rows[6].dso_angle_deg = 40;  // atlas3d/c
  worse.rows[6].dso_unstable = true;
  c = compare_runs(base, worse, Gate{});
  ASSERT_EQ(c.regressions.size(), 2u) << c.regressions.size();
  EXPECT_NE(c.regressions[0].find("mean angle rose by 9.75 deg"), std::string::npos) << c.regressions[0];
  EXPECT_NE(c.regressions[1].find("share unstable rose by 0.250"), std::string::npos) << c.regressions[1];
  EXPECT_NE(c.table.find("DSO share unstable"), std::string::npos);
}

}  // namespace
}  // namespace atlas
