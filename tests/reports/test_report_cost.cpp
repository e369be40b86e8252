// The refinement cost table: a row returned as is counts in the means over refined rows but not in
// the mean over changed rows, and the table says how many rows changed; Table 1 shows the fidelity.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "reports/report_data.h"
#include "reports/report_tables.h"

namespace atlas {
namespace {

ReportRow refined_row(const std::string& id, double chamfer_pct, double hausdorff_pct) {
  ReportRow r;
  r.id = id;
  r.source = "given";
  r.method = "atlas3d";
  r.refined = true;
  r.trd = 0.01;
  r.chamfer_pct = chamfer_pct;
  r.hausdorff_pct = hausdorff_pct;
  r.volume_change_pct = 0;
  return r;
}

TEST(RefinementCost, ARowReturnedAsIsIsNotAChangedRow) {
  StoreView store;
  store.root = "store";
  store.rows = {refined_row("a", 0.6, 5.0), refined_row("b", 0.2, 3.0), refined_row("c", 1e-14, 1e-13)};
  const ReportData d = report_data(store, BootstrapSettings{});
  ASSERT_EQ(d.groups.size(), 1u);
  const GroupSummary& g = d.groups[0];
  EXPECT_EQ(g.changed, 2u);
  ASSERT_TRUE(g.chamfer_pct && g.chamfer_changed_pct);
  EXPECT_NEAR(g.chamfer_pct->mean, 0.8 / 3, 1e-12);
  EXPECT_NEAR(g.chamfer_changed_pct->mean, 0.4, 1e-12);
  EXPECT_EQ(g.chamfer_changed_pct->n, 2u);
  bool found = false, table1 = false;
  for (const ReportTable& t : report_tables(d)) {
    if (t.title.rfind("Table 1", 0) == 0) {  // fidelity beside stability
      table1 = true;
      ASSERT_EQ(t.rows.size(), 1u);
      ASSERT_EQ(t.header.size(), t.rows[0].size());
      const auto at = std::find(t.header.begin(), t.header.end(), "Chamfer % of diagonal");
      ASSERT_NE(at, t.header.end());
      EXPECT_EQ(t.rows[0][at - t.header.begin()].substr(0, 4), "0.27");
    }
    if (t.title.rfind("Refinement cost", 0) != 0) continue;
    found = true;
    ASSERT_EQ(t.rows.size(), 1u);
    ASSERT_EQ(t.header.size(), t.rows[0].size());
    EXPECT_EQ(t.header[6], "changed rows");
    EXPECT_EQ(t.rows[0][6], "2 of 3");
    EXPECT_EQ(t.rows[0][7].substr(0, 4), "0.40");
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(table1);
}

TEST(RefinementCost, NoChangedRowLeavesTheColumnEmpty) {
  StoreView store;
  store.root = "store";
  store.rows = {refined_row("a", 0.0, 0.0)};
  const ReportData d = report_data(store, BootstrapSettings{});
  ASSERT_EQ(d.groups.size(), 1u);
  EXPECT_EQ(d.groups[0].changed, 0u);
  EXPECT_FALSE(d.groups[0].chamfer_changed_pct);
}

TEST(RefinementCost, TheVolumeChangeHasItsMedianAndSaysWhichRowsAreReadAgainstTheirBox) {
  StoreView store;
  store.root = "store";
  store.rows = {refined_row("a", 0.3, 1.0), refined_row("b", 0.3, 1.0), refined_row("c", 0.3, 1.0)};
  store.rows[0].volume_change_pct = 1;
  store.rows[1].volume_change_pct = 2;
  store.rows[2].volume_change_pct = 60;  // a thin shape, read against its box
  store.rows[2].volume_against_box = true;
  const ReportData d = report_data(store, BootstrapSettings{});
  ASSERT_TRUE(d.groups[0].volume_change_median);
  EXPECT_DOUBLE_EQ(*d.groups[0].volume_change_median, 2);
  EXPECT_NEAR(d.groups[0].volume_change_pct->mean, 21, 1e-12);
  EXPECT_EQ(d.groups[0].volume_against_box, 1u);
  bool found = false;
  for (const ReportTable& t : report_tables(d)) {
    if (t.title.rfind("Refinement cost", 0) != 0) continue;
    found = true;
    EXPECT_EQ(t.header[3], "volume change % (mean; median)");
    EXPECT_EQ(t.rows[0][3], "21.00; 2.00");
    EXPECT_NE(t.note.find("bounding box's for a shape whose own volume is under 1 %"), std::string::npos);
    EXPECT_NE(t.note.find(": 1 row."), std::string::npos) << t.note;
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace atlas
