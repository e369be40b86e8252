// The real-world tallies: the paper's own counts give its overall rates, the Wilson interval
// matches its closed form, and a bad CSV is refused with the file and line named.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reports/tally.h"

namespace atlas {
namespace {

const std::vector<std::string> kFigures = {"Broccoli", "Egg",       "Horse",        "Kangaroo",
                                           "Konan",    "Mannequin", "Snowboarding", "Ultraman"};

// A CSV with `per_figure` trials of each figure and method, the first successes[m][f] of them successes.
std::string trials_csv(int per_figure, const std::vector<int>& baseline, const std::vector<int>& atlas3d) {
  std::string text = "figure,method,trial,success\n";
  for (size_t f = 0; f < kFigures.size(); ++f)
    for (const auto& [method, successes] : {std::pair{"baseline", &baseline}, std::pair{"atlas3d", &atlas3d}})
      for (int t = 0; t < per_figure; ++t)
        text +=
            kFigures[f] + "," + method + "," + std::to_string(t + 1) + "," + (t < (*successes)[f] ? "1" : "0") + "\n";
  return text;
}

// The Wilson score interval written out once more, for the comparison.
std::pair<double, double> wilson_closed_form(double k, double n, double z) {
  const double p = k / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {centre - half, centre + half};
}

std::string error_of(const std::string& text) {
  try {
    parse_trials(text, "trials.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Tally, PaperUserStudyGivesSevenAndNinetyTwoPointTwoFivePercent) {
  const TrialTally t = tally_trials(
      parse_trials(trials_csv(50, {0, 0, 8, 4, 6, 2, 1, 7}, {44, 46, 40, 48, 47, 50, 45, 49}), "user_study.csv"));
  EXPECT_EQ(t.figures, kFigures);
  ASSERT_EQ(t.methods, (std::vector<std::string>{"baseline", "atlas3d"}));
  EXPECT_EQ(t.overall[0].successes, 28);
  EXPECT_EQ(t.overall[0].trials, 400);
  EXPECT_NEAR(100 * t.overall[0].rate, 7.00, 1e-12);
  EXPECT_EQ(t.overall[1].successes, 369);
  EXPECT_NEAR(100 * t.overall[1].rate, 92.25, 1e-12);
  EXPECT_EQ(t.cells.at({"Mannequin", "atlas3d"}).successes, 50);
  EXPECT_EQ(t.cells.at({"Horse", "baseline"}).trials, 50);
  EXPECT_EQ(percent_text(t.overall[1].rate), "92.25");
}

TEST(Tally, PaperRobotArmGivesSixPointTwoFiveAndNinetyPointSixTwoFivePercent) {
  const TrialTally t =
      tally_trials(parse_trials(trials_csv(4, {0, 0, 1, 0, 0, 0, 0, 1}, {3, 4, 3, 4, 4, 4, 3, 4}), "robot_arm.csv"));
  EXPECT_EQ(t.overall[0].trials, 32);
  EXPECT_NEAR(100 * t.overall[0].rate, 6.25, 1e-12);
  EXPECT_NEAR(100 * t.overall[1].rate, 90.625, 1e-12);
  EXPECT_EQ(percent_text(t.overall[0].rate), "6.25");
  EXPECT_EQ(percent_text(t.overall[1].rate), "90.625");
}

TEST(Tally, WilsonIntervalMatchesTheClosedForm) {
  // 0 of n: [0, z^2 / (n + z^2)]; n of n: [n / (n + z^2), 1].
  const double z2 = kWilsonZ95 * kWilsonZ95;
  const SuccessCount none = wilson_interval(0, 50), all = wilson_interval(50, 50);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, z2 / (50 + z2), 1e-6);
  EXPECT_NEAR(100 * none.high, 7.13, 0.01);  // to the two decimals written
  EXPECT_NEAR(all.low, 50 / (50 + z2), 1e-6);
  EXPECT_NEAR(100 * all.low, 92.87, 0.01);  // to the two decimals written
  EXPECT_EQ(all.high, 1.0);
  for (const auto& [k, n] : {std::pair{46, 50}, std::pair{369, 400}, std::pair{1, 4}, std::pair{29, 32}}) {
    const SuccessCount c = wilson_interval(k, n);
    const auto [low, high] = wilson_closed_form(k, n, kWilsonZ95);
    EXPECT_NEAR(c.low, low, 1e-6) << k << "/" << n;
    EXPECT_NEAR(c.high, high, 1e-6) << k << "/" << n;
    EXPECT_LT(c.low, c.rate);
    EXPECT_GT(c.high, c.rate);
  }
  // 46 of 50, as the tables print it.
  EXPECT_NEAR(100 * wilson_interval(46, 50).low, 81.16, 0.01);   // to the two decimals written
  EXPECT_NEAR(100 * wilson_interval(46, 50).high, 96.85, 0.01);  // to the two decimals written
  EXPECT_THROW(wilson_interval(5, 4), std::invalid_argument);
}

TEST(Tally, ColumnsInAnyOrderAndEverySpellingOfSuccess) {
  const std::vector<Trial> trials = parse_trials(
      "\xEF\xBB\xBF# comment\n\n Success , TRIAL,method,figure,notes\r\n"
      "1,a,m,Egg,x\n"
      "true,b,m,Egg,\n"
      "YES,c,m,Egg,\"said \"\"fine\"\", then fell\"\n"
      "success,d,m,Egg,\n"
      "  # an aside\n"
      "0,e,m,Egg,\n"
      "False,f,m,Egg,\n"
      "no,g,m,\"Egg\",\n"
      "fail,h,m,Egg,\n",
      "t.csv");
  ASSERT_EQ(trials.size(), 8u);
  int successes = 0;
  for (const Trial& t : trials) {
    EXPECT_EQ(t.figure, "Egg");
    EXPECT_EQ(t.method, "m");
    successes += t.success;
  }
  EXPECT_EQ(successes, 4);
  EXPECT_EQ(trials[0].line, 4);
  EXPECT_EQ(trials[3].line, 7);
}

TEST(Tally, BadSuccessValueNamesTheFileLineAndValue) {
  const std::string e = error_of("figure,method,trial,success\nEgg,m,1,1\n\nEgg,m,2,maybe\n");
  EXPECT_NE(e.find("trials.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("line 4"), std::string::npos) << e;
  EXPECT_NE(e.find("'maybe'"), std::string::npos) << e;
}

TEST(Tally, MissingColumnIsNamed) {
  const std::string e = error_of("# trials\nfigure,method,success\nEgg,m,1\n");
  EXPECT_NE(e.find("trials.csv: line 2"), std::string::npos) << e;
  EXPECT_NE(e.find("'trial'"), std::string::npos) << e;
}

TEST(Tally, OtherBadFilesAreRefused) {
  EXPECT_NE(error_of("").find("no header"), std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success\n# none\n").find("no trials"), std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success\nEgg,m,1\n").find("line 2: 3 fields"), std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success\n,m,1,1\n").find("empty figure"), std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success,figure\nEgg,m,1,1,Egg\n").find("'figure' twice"), std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success\nEgg,m,1,1\nEgg,m,1,0\n").find("already given on line 2"),
            std::string::npos);
  EXPECT_NE(error_of("figure,method,trial,success\n\"Egg,m,1,1\n").find("not closed"), std::string::npos);
}

TEST(Tally, TablesKeepFirstAppearanceOrderAndEndWithOverall) {
  const TrialTally t = tally_trials(
      parse_trials("figure,method,trial,success\nZebra,new,1,1\nAnt,old,1,0\nAnt,new,1,1\nZebra,new,2,0\n", "t.csv"));
  EXPECT_EQ(t.figures, (std::vector<std::string>{"Zebra", "Ant"}));
  EXPECT_EQ(t.methods, (std::vector<std::string>{"new", "old"}));
  const TallyTable table = tally_table(t);
  EXPECT_EQ(table.header, (std::vector<std::string>{"Figure", "new", "old"}));
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.rows[0][2], "-");  // Zebra has no trial of 'old'
  EXPECT_EQ(table.rows[0][1].substr(0, 5), "50.0 ");
  EXPECT_EQ(table.rows[2][0], "Overall");
  EXPECT_NE(table.rows[2][1].find("(2/3)"), std::string::npos);
  const std::string md = tally_markdown(t, "Trials");
  EXPECT_EQ(md.rfind("## Trials", 0), 0u);
  EXPECT_NE(md.find("| **Overall** |"), std::string::npos);
  const std::string tex = tally_latex(t, "Trials");
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
  EXPECT_NE(tex.find("\\midrule\nOverall"), std::string::npos);
  EXPECT_NE(tex.find("95 \\% interval"), std::string::npos);
}

}  // namespace
}  // namespace atlas
