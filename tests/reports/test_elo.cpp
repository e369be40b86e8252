// The Bradley-Terry fit against closed forms, known ratings, frozen boards and hopeless methods.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/random/counter_rng.h"
#include "reports/elo_board.h"
#include "reports/elo_fit.h"

namespace atlas {
namespace {

std::vector<Game> split(const std::string& a, const std::string& b, int wins_a, int wins_b) {
  std::vector<Game> g;
  for (int k = 0; k < wins_a; ++k) g.push_back({"p" + std::to_string(g.size()), a, b, 1});
  for (int k = 0; k < wins_b; ++k) g.push_back({"p" + std::to_string(g.size()), a, b, 0});
  return g;
}

TEST(Elo, PapersSevenToFiveSplit) {
  // Paper Table 1: Magic3D 1029.226, Atlas3D 970.774 are the ratings of 7 wins to 5, no anchor.
  EloSettings s;
  s.resamples = 0;
  const EloFit f = fit_elo(split("magic3d", "atlas3d", 7, 5), s);
  EXPECT_NEAR(f.ratings.at("magic3d").elo, 1029.226, 1e-3);
  EXPECT_NEAR(f.ratings.at("atlas3d").elo, 970.774, 1e-3);
  // the closed form: the difference is 400 log10(7/5), the mean 1000
  EXPECT_NEAR(f.ratings.at("magic3d").elo - f.ratings.at("atlas3d").elo, 400 * std::log10(7.0 / 5.0), 1e-9);
  EXPECT_FALSE(f.regularised);
  EXPECT_EQ(f.ratings.at("magic3d").games, 12);
}

TEST(Elo, DrawCountsAsAWinForBoth) {
  // 3 wins, 1 loss and 2 draws: A = [[5, 3], [3, 5]] -> ratio 5 : 3.
  std::vector<Game> g = split("a", "b", 3, 1);
  g.push_back({"d1", "a", "b", 0.5});
  g.push_back({"d2", "b", "a", 0.5});
  EloSettings s;
  s.resamples = 0;
  const EloFit f = fit_elo(g, s);
  EXPECT_NEAR(f.ratings.at("a").elo - f.ratings.at("b").elo, 400 * std::log10(5.0 / 3.0), 1e-9);
  EXPECT_NEAR(f.ratings.at("a").wins, 4.0, 1e-12);
}

TEST(Elo, AnchorHoldsItsRating) {
  EloSettings s;
  s.resamples = 0;
  s.fixed = {{"atlas3d", 1000}};
  const EloFit f = fit_elo(split("magic3d", "atlas3d", 7, 5), s);
  EXPECT_EQ(f.ratings.at("atlas3d").elo, 1000);
  EXPECT_NEAR(f.ratings.at("magic3d").elo, 1000 + 400 * std::log10(1.4), 1e-9);
}

// A tournament drawn from known ratings: every pair meets on every prompt.
std::vector<Game> tournament(const std::map<std::string, double>& truth, int prompts, uint64_t seed) {
  std::vector<Game> games;
  uint64_t state = splitmix64(seed);
  for (int p = 0; p < prompts; ++p)
    for (auto a = truth.begin(); a != truth.end(); ++a)
      for (auto b = std::next(a); b != truth.end(); ++b) {
        state = splitmix64(state);
        const double pa = 1 / (1 + std::pow(10.0, (b->second - a->second) / 400));
        games.push_back({"p" + std::to_string(p), a->first, b->first, unit_interval(state) < pa ? 1.0 : 0.0});
      }
  return games;
}

TEST(Elo, RecoversKnownRatingsWithinTheInterval) {
  const std::map<std::string, double> truth = {{"a", 1150}, {"b", 1050}, {"c", 950}, {"d", 850}};  // mean 1000
  int covered = 0, total = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    EloSettings s;
    s.resamples = 300;
    s.seed = seed;
    s.key = "test";
    const EloFit f = fit_elo(tournament(truth, 60, seed), s);
    for (const auto& [name, elo] : truth) {
      const EloRating& r = f.ratings.at(name);
      EXPECT_LE(r.low, r.elo);
      EXPECT_GE(r.high, r.elo);
      covered += r.low <= elo && elo <= r.high;
      ++total;
    }
  }
  EXPECT_GE(covered, int(0.9 * total)) << covered << " of " << total;
}

TEST(Elo, FrozenBoardUnchangedWhenAMethodJoins) {
  const std::map<std::string, double> truth = {{"a", 1100}, {"b", 1000}, {"c", 900}};
  std::vector<Game> games = tournament(truth, 30, 7);
  std::vector<Judgment> js;
  for (const Game& g : games)
    js.push_back({g.prompt, g.a, g.b, "overall", g.result == 1 ? "left" : "right", "test", "", "", ""});
  BoardSettings s;
  s.resamples = 50;
  const nlohmann::json first = elo_board(js, s);
  // a new method plays a and c on new prompts
  for (int k = 0; k < 10; ++k) {
    js.push_back({"n" + std::to_string(k), "new", "a", "overall", k % 3 == 0 ? "left" : "right", "test", "", "", ""});
    js.push_back({"m" + std::to_string(k), "c", "new", "overall", k % 2 == 0 ? "left" : "right", "test", "", "", ""});
  }
  s.frozen = first;
  const nlohmann::json second = elo_board(js, s);
  for (const std::string m : {"a", "b", "c"}) {
    EXPECT_EQ(second["criteria"]["overall"]["ratings"][m]["elo"], first["criteria"]["overall"]["ratings"][m]["elo"])
        << m;
    EXPECT_TRUE(second["criteria"]["overall"]["ratings"][m]["fixed"].get<bool>());
  }
  const double fresh = second["criteria"]["overall"]["ratings"]["new"]["elo"].get<double>();
  EXPECT_TRUE(std::isfinite(fresh));
  EXPECT_FALSE(second["criteria"]["overall"]["ratings"]["new"]["fixed"].get<bool>());
}

TEST(Elo, NeverWinningMethodIsFiniteAndNoted) {
  std::vector<Game> g = split("good", "bad", 6, 0);
  for (const Game& x : split("good", "mid", 4, 4)) g.push_back(x);
  EloSettings s;
  s.resamples = 100;
  s.key = "test";
  const EloFit f = fit_elo(g, s);
  ASSERT_TRUE(f.regularised);
  for (const auto& [name, r] : f.ratings) {
    EXPECT_TRUE(std::isfinite(r.elo)) << name;
    EXPECT_TRUE(std::isfinite(r.low) && std::isfinite(r.high)) << name;
  }
  EXPECT_LT(f.ratings.at("bad").elo, f.ratings.at("mid").elo);
  ASSERT_FALSE(f.notes.empty());
  EXPECT_NE(f.notes[0].find("bad never won"), std::string::npos) << f.notes[0];
}

TEST(Elo, SameSeedSameInterval) {
  const std::vector<Game> g = tournament({{"a", 1100}, {"b", 1000}, {"c", 900}}, 20, 3);
  EloSettings s;
  s.resamples = 200;
  s.seed = 5;
  s.key = "x";
  const EloFit f1 = fit_elo(g, s), f2 = fit_elo(g, s);
  for (const auto& [name, r] : f1.ratings) {
    EXPECT_EQ(r.low, f2.ratings.at(name).low);
    EXPECT_EQ(r.high, f2.ratings.at(name).high);
  }
}

TEST(Judgments, GptEval3dRoundTrip) {
  std::vector<Judgment> js = {
      {"p1", "given/baseline", "given/atlas3d", "overall", "right", "human:a", "b1.json", "2026-12-17T00:00:00Z", ""},
      {"p2", "given/atlas3d", "given/baseline", "overall", "tie", "human:a", "b2.json", "2026-12-17T00:00:00Z", ""},
      {"p1", "given/baseline", "given/atlas3d", "3d-plausibility", "left", "human:a", "b1.json", "2026-12-17T00:00:00Z",
       ""},
  };
  const nlohmann::json doc = to_gpteval3d(js);
  // Keyed by GPTEval3D's criterion index, as its get_elo_scores reads comparisons[str(cid)].
  EXPECT_EQ(doc.size(), 2u);
  EXPECT_EQ(doc["5"][0]["result"], 1);
  EXPECT_EQ(doc["5"][1]["result"], 0);
  EXPECT_EQ(doc["1"][0]["result"], -1);
  const std::vector<Judgment> back = from_gpteval3d(doc, "imported", "doc.json");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(to_gpteval3d(back), doc);  // the file form survives the round trip exactly
  BoardSettings s;
  s.resamples = 0;
  const nlohmann::json a = elo_board(js, s), b = elo_board(back, s);
  for (const std::string c : {"overall", "3d-plausibility"})
    for (const std::string m : {"given/baseline", "given/atlas3d"}) {
      EXPECT_NEAR(a["criteria"][c]["ratings"][m]["elo"].get<double>(),
                  b["criteria"][c]["ratings"][m]["elo"].get<double>(), 1e-9);
      EXPECT_EQ(a["criteria"][c]["ratings"][m]["games"], b["criteria"][c]["ratings"][m]["games"]);
    }
  EXPECT_THROW(
      from_gpteval3d(nlohmann::json::parse(R"({"overall": [{"m1": "a", "m2": "b", "result": 2}]})"), "x", "f.json"),
      std::invalid_argument);
  EXPECT_THROW(from_gpteval3d(nlohmann::json::parse(R"({"beauty": []})"), "x", "f.json"), std::invalid_argument);
}

TEST(Judgments, GptEval3dKeysInEachOfTheirThreeForms) {
  // Our id, GPTEval3D's index (its int key after JSON) and its config.json name all read the same.
  const char* games = R"([{"m1": "a", "m2": "b", "result": -1}, {"m1": "b", "m2": "a", "result": 0}])";
  std::vector<std::vector<Judgment>> read;
  for (const std::string key : {"3d-plausibility", "1", "[1] 3D Plausibility"})
    read.push_back(from_gpteval3d(nlohmann::json{{key, nlohmann::json::parse(games)}}, "x", "f.json"));
  for (const std::vector<Judgment>& js : read) {
    ASSERT_EQ(js.size(), 2u);
    EXPECT_EQ(js[0].criterion, "3d-plausibility");
    EXPECT_EQ(js[0].winner, "left");
    EXPECT_EQ(js[1].winner, "tie");
    EXPECT_EQ(to_gpteval3d(js), to_gpteval3d(read[0]));
  }
  // Mixed forms in one file are fine; two keys for one criterion, or a wrong name, are errors.
  const nlohmann::json mixed = {{"0", nlohmann::json::parse(games)}, {"[5] Overall", nlohmann::json::parse(games)}};
  EXPECT_EQ(from_gpteval3d(mixed, "x", "f.json").size(), 4u);
  try {
    from_gpteval3d(nlohmann::json{{"1", nlohmann::json::array()}, {"3d-plausibility", nlohmann::json::array()}}, "x",
                   "f.json");
    FAIL() << "two keys of one criterion were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("name the same criterion"), std::string::npos) << e.what();
  }
  for (const std::string bad : {"6", "[1] Overall", "-1", "01"})
    EXPECT_THROW(from_gpteval3d(nlohmann::json{{bad, nlohmann::json::array()}}, "x", "f.json"), std::invalid_argument)
        << bad;
}

TEST(Judgments, LineRoundTripAndRejects) {
  const Judgment j{"p1", "a/m", "b/m", "overall", "left", "proxy:physics", "bundles/x.json", "2026-12-17T01:02:03Z",
                   ""};
  const Judgment back = parse_judgment(judgment_line(j));
  EXPECT_EQ(judgment_line(back), judgment_line(j));
  EXPECT_THROW(
      parse_judgment(R"({"prompt":"p","left":"a","right":"b","criterion":"overall","winner":"both","judge":"x"})"),
      std::invalid_argument);
  EXPECT_THROW(
      parse_judgment(R"({"prompt":"p","left":"a","right":"a","criterion":"overall","winner":"tie","judge":"x"})"),
      std::invalid_argument);
  EXPECT_THROW(
      parse_judgment(R"({"prompt":"p","left":"a","right":"b","criterion":"beauty","winner":"tie","judge":"x"})"),
      std::invalid_argument);
  EXPECT_THROW(parse_judgment("{\"prompt\":\"p\",\"le"), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
