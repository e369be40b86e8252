// `prompts select`: a seeded draw without replacement from a prompt library, the same on every
// platform and run, minus an exclusion list; errors that name the file.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/ingest/prompt_exclusions.h"
#include "harness/ingest/prompt_selection.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

constexpr int kLibrarySize = 40;

class PromptSelect : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-select-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    nlohmann::json library = {{"magic3d", {"a squirrel", "a frog"}}, {"dreamfusion", nlohmann::json::array()}};
    for (int i = 0; i < kLibrarySize; ++i) library["dreamfusion"].push_back(prompt(i));
    write("prompt_library.json", library.dump(2));
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string prompt(int i) { return "a DSLR photo of object " + std::to_string(i) + ": on a table"; }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  PromptSelectionRequest request(uint64_t seed = 7, int64_t count = 15) const {
    PromptSelectionRequest r;
    r.library_path = (dir_ / "prompt_library.json").string();
    r.key = "dreamfusion";
    r.count = count;
    r.seed = seed;
    r.set_name = "drawn";
    return r;
  }
  static std::vector<size_t> indices(const PromptSelection& s) {
    std::vector<size_t> out;
    for (const auto& p : s.set["prompts"]) out.push_back(p["library_index"].get<size_t>());
    return out;
  }
  fs::path dir_;
};

TEST_F(PromptSelect, DrawsCountDistinctIndicesInLibraryOrder) {
  const PromptSelection s = select_prompts(request());
  const std::vector<size_t> idx = indices(s);
  ASSERT_EQ(idx.size(), 15u);
  EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  EXPECT_EQ(std::set<size_t>(idx.begin(), idx.end()).size(), 15u);
  for (const auto& p : s.set["prompts"]) {
    const size_t i = p["library_index"];
    EXPECT_LT(i, static_cast<size_t>(kLibrarySize));
    EXPECT_EQ(p["prompt"], prompt(static_cast<int>(i)));
    char id[32];
    std::snprintf(id, sizeof id, "dreamfusion-%03zu", i);
    EXPECT_EQ(p["id"], id);
  }
}

TEST_F(PromptSelect, RecipeIsRecorded) {
  const nlohmann::ordered_json set = select_prompts(request()).set;
  EXPECT_EQ(set["name"], "drawn");
  EXPECT_EQ(set["version"], "1");
  const nlohmann::ordered_json& r = set["recipe"];
  EXPECT_EQ(r["library"], "prompt_library.json");
  EXPECT_EQ(r["key"], "dreamfusion");
  EXPECT_EQ(r["library_size"], kLibrarySize);
  EXPECT_EQ(r["count"], 15);
  EXPECT_EQ(r["seed"], 7u);
  EXPECT_EQ(r["drawn"], 15);
  EXPECT_EQ(r["excluded"], 0);
  EXPECT_EQ(r["method"], "partial Fisher-Yates over splitmix64(seed, step), library order");
}

TEST_F(PromptSelect, SameArgumentsWriteTheSameBytes) {
  write_prompt_selection(request(), (dir_ / "a.json").string());
  write_prompt_selection(request(), (dir_ / "b.json").string());
  const std::string a = read(dir_ / "a.json");
  EXPECT_FALSE(a.empty());
  // The set's name is part of the file, so both runs name it the same.
  EXPECT_EQ(a, read(dir_ / "b.json"));
}

TEST_F(PromptSelect, AnotherSeedGivesAnotherDraw) {
  EXPECT_NE(indices(select_prompts(request(7))), indices(select_prompts(request(8))));
}

// Pins the generator: a change of the shuffle, the key of a step or the modulo rule fails here.
// The values come from this implementation and agree with an independent Python reading of the
// documented rule (r_i = SplitMix64 output i seeded with `seed`, j = i + r_i mod (n - i)).
TEST(DrawPromptIndices, GoldenDraws) {
  EXPECT_EQ(draw_prompt_indices(40, 15, 7),
            (std::vector<size_t>{2, 3, 7, 8, 9, 10, 16, 17, 18, 20, 23, 24, 25, 34, 38}));
  const std::vector<size_t> paper = draw_prompt_indices(415, 150, 0);
  ASSERT_EQ(paper.size(), 150u);
  EXPECT_EQ(std::vector<size_t>(paper.begin(), paper.begin() + 10),
            (std::vector<size_t>{6, 9, 11, 16, 18, 20, 21, 23, 26, 28}));
}

TEST(DrawPromptIndices, DrawingEverythingGivesEveryIndex) {
  const std::vector<size_t> all = draw_prompt_indices(25, 25, 123);
  for (size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], i);
}

TEST(DrawPromptIndices, ZeroOrTooManyIsABadArgument) {
  EXPECT_THROW(draw_prompt_indices(10, 0, 1), std::invalid_argument);
  EXPECT_THROW(draw_prompt_indices(10, 11, 1), std::invalid_argument);
}

TEST_F(PromptSelect, ExcludingThreeDrawnPromptsLeavesTwelve) {
  const std::vector<size_t> drawn = indices(select_prompts(request()));
  // One as written, one with other case and spacing, one in a comment (not excluded), then one more.
  PromptSelectionRequest r = request();
  r.exclude_path =
      write("exclude.txt", "# removed by hand\n\n" + prompt(static_cast<int>(drawn[0])) +
                               "\n  A DSLR  PHOTO of object " + std::to_string(drawn[4]) + ": on a table \r\n# " +
                               prompt(static_cast<int>(drawn[5])) + "\n" + prompt(static_cast<int>(drawn[9])) + "\n");
  const PromptSelection s = select_prompts(r);
  EXPECT_EQ(s.excluded, 3u);
  EXPECT_EQ(s.set["recipe"]["excluded"], 3);
  EXPECT_EQ(s.set["recipe"]["drawn"], 15);
  const std::vector<size_t> kept = indices(s);
  ASSERT_EQ(kept.size(), 12u);
  for (const size_t gone : {drawn[0], drawn[4], drawn[9]}) EXPECT_EQ(std::count(kept.begin(), kept.end(), gone), 0);
  EXPECT_EQ(std::count(kept.begin(), kept.end(), drawn[5]), 1);
  EXPECT_TRUE(s.warnings.empty());
}

TEST_F(PromptSelect, JsonExclusionListsAndUndrawnExclusionsAreWarnedAbout) {
  const std::vector<size_t> drawn = indices(select_prompts(request()));
  std::set<size_t> drawn_set(drawn.begin(), drawn.end());
  size_t undrawn = 0;
  while (drawn_set.count(undrawn) != 0) ++undrawn;
  PromptSelectionRequest r = request();
  r.exclude_path = write(
      "exclude.json",
      nlohmann::json({prompt(static_cast<int>(drawn[1])), prompt(static_cast<int>(undrawn)), "a typo prompt"}).dump());
  PromptSelection s = select_prompts(r);
  EXPECT_EQ(s.excluded, 1u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find(prompt(static_cast<int>(undrawn))), std::string::npos) << s.warnings[0];
  EXPECT_NE(s.warnings[0].find("a typo prompt\" (not in the library at all)"), std::string::npos) << s.warnings[0];

  r.exclude_path =
      write("exclude_set.json",
            nlohmann::json({{"prompts", {{{"id", "x"}, {"prompt", prompt(static_cast<int>(drawn[2]))}}}}}).dump());
  s = select_prompts(r);
  EXPECT_EQ(s.excluded, 1u);
  EXPECT_EQ(indices(s).size(), 14u);
}

TEST_F(PromptSelect, CountAboveTheLibrarySizeIsAnErrorNamingBothNumbersAndTheFile) {
  try {
    select_prompts(request(7, 41));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("prompt_library.json"), std::string::npos) << what;
    EXPECT_NE(what.find("41"), std::string::npos) << what;
    EXPECT_NE(what.find("40"), std::string::npos) << what;
  }
}

TEST_F(PromptSelect, MissingKeyIsAnErrorNamingTheFileAndTheKeysPresent) {
  PromptSelectionRequest r = request();
  r.key = "magic4d";
  try {
    select_prompts(r);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("prompt_library.json"), std::string::npos) << what;
    EXPECT_NE(what.find("magic4d"), std::string::npos) << what;
    EXPECT_NE(what.find("dreamfusion, magic3d"), std::string::npos) << what;
  }
}

TEST_F(PromptSelect, NonStringLibraryEntryIsAnErrorNamingTheEntry) {
  write("prompt_library.json", R"({"dreamfusion": ["a cat", 3]})");
  try {
    select_prompts(request(7, 1));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dreamfusion[1]"), std::string::npos) << e.what();
  }
}

TEST_F(PromptSelect, BadExclusionEntryIsAnErrorNamingTheFile) {
  PromptSelectionRequest r = request();
  r.exclude_path = write("exclude.json", R"(["a cat", {"text": "a dog"}])");
  try {
    select_prompts(r);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exclude.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace atlas
