// `ingest threestudio` on a fake outputs folder: latest trial and export chosen, bad folders
// skipped, prompts grouped across experiments, ids from a prompt set, relative paths, same bytes
// twice; prompt set loading and the slug rule.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/text_excerpt.h"
#include "harness/ingest/prompt_set.h"
#include "harness/ingest/prompt_slug.h"
#include "harness/ingest/threestudio_ingest.h"
#include "harness/ingest/threestudio_trial.h"
#include "harness/run/suite.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// A threestudio parsed.yaml whose prompt line is `prompt_line` (already YAML-quoted as wanted).
std::string parsed_yaml(const std::string& prompt_line) {
  return "name: dreamfusion-sd\n"
         "tag: some_tag\n"
         "seed: 0\n"
         "system_type: dreamfusion-system\n"
         "system:\n"
         "  prompt_processor_type: stable-diffusion-prompt-processor\n"
         "  prompt_processor:\n"
         "    pretrained_model_name_or_path: stabilityai/stable-diffusion-2-1-base\n" +
         prompt_line +
         "    negative_prompt: ''\n"
         "  guidance:\n"
         "    guidance_scale: 100.0\n";
}

class IngestThreestudio : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-ingest-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    outputs_ = dir_ / "outputs";
    const std::string owl = "    prompt: 'a ceramic owl: sitting on a book'\n";
    trial("magic3d-coarse", "a_ceramic_owl@20230921-153012", owl, {"it5000"});
    trial("magic3d-coarse", "a_red_apple@20230920-100000", "    prompt: a red apple\n", {"it5000"});
    // The newer trial: it900 sorts after it5000 as text, it9999 has no model.obj.
    trial("magic3d-coarse", "a_red_apple@20230921-120000", "    prompt: a red apple\n", {"it900", "it3000", "it5000"});
    fs::create_directories(outputs_ / "magic3d-coarse" / "a_red_apple@20230921-120000" / "save" / "it9999-export");
    write(outputs_ / "magic3d-coarse" / "a_red_apple@20230921-120000" / "save" / "it9999-export" / "model.mtl", "");
    trial("magic3d-coarse", "a_broken@20230922-000000", "", {"it5000"});  // no parsed.yaml
    // The same owl, written with other case and spacing.
    trial("mymethod", "a_ceramic_owl@20240101-000000", "    prompt: \"A ceramic  owl: sitting on a book \"\n",
          {"it2000"});
    trial("mymethod", "a_lonely_teapot@20240101-000000", "    prompt: a lonely teapot\n", {});  // no export
    write(outputs_ / "mymethod" / "a_lonely_teapot@20240101-000000" / "save" / "it100-0.png", "png");
    trial("mymethod", "a_keyless@20240101-000000", "    prompt_typo: a keyless prompt\n", {"it1000"});
    trial("mymethod", "a_tiny_robot@20240101-000000", "    prompt: 'a \"tiny\" robot''s head: beep, #1'\n", {"it1500"});
    write(outputs_ / "README.txt", "not an experiment");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
  }
  /// A trial folder with parsed.yaml (unless `prompt_line` is empty) and one export per iteration.
  void trial(const std::string& experiment, const std::string& folder, const std::string& prompt_line,
             const std::vector<std::string>& iterations) {
    const fs::path t = outputs_ / experiment / folder;
    fs::create_directories(t / "ckpts");
    if (!prompt_line.empty()) write(t / "configs" / "parsed.yaml", parsed_yaml(prompt_line));
    for (const std::string& it : iterations)
      write(t / "save" / (it + "-export") / "model.obj",
            "# " + folder + " " + it + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  }
  ThreestudioIngestOptions options(const std::string& suite = "suites/suite.json") const {
    ThreestudioIngestOptions o;
    o.outputs_dir = outputs_.string();
    o.suite_path = (dir_ / suite).string();
    return o;
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static const IngestedPrompt& entry(const ThreestudioSuite& s, const std::string& id) {
    for (const IngestedPrompt& e : s.entries)
      if (e.id == id) return e;
    throw std::runtime_error("no entry " + id);
  }
  fs::path dir_, outputs_;
};

TEST_F(IngestThreestudio, OneEntryPerPromptWithSlugIdsSortedById) {
  const ThreestudioSuite s = ingest_threestudio(options());
  ASSERT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.entries[0].id, "a-ceramic-owl-sitting-on-a-book");
  EXPECT_EQ(s.entries[1].id, "a-red-apple");
  EXPECT_EQ(s.entries[2].id, "a-tiny-robot-s-head-beep-1");
  EXPECT_EQ(s.experiments, (std::vector<std::string>{"magic3d-coarse", "mymethod"}));
}

TEST_F(IngestThreestudio, SharedPromptHasOneSourcePerExperimentSortedByLabel) {
  const ThreestudioSuite s = ingest_threestudio(options());
  const IngestedPrompt& owl = entry(s, "a-ceramic-owl-sitting-on-a-book");
  ASSERT_EQ(owl.sources.size(), 2u);
  EXPECT_EQ(owl.sources[0].label, "magic3d-coarse");
  EXPECT_EQ(owl.sources[1].label, "mymethod");
  EXPECT_EQ(owl.sources[1].export_name, "it2000-export");
  EXPECT_EQ(owl.sources[1].trial, "a_ceramic_owl@20240101-000000");
  EXPECT_EQ(owl.prompt, "a ceramic owl: sitting on a book");  // the first experiment's text
}

TEST_F(IngestThreestudio, LatestTrialAndHighestIterationWithAMesh) {
  const ThreestudioSuite s = ingest_threestudio(options());
  const IngestedPrompt& apple = entry(s, "a-red-apple");
  ASSERT_EQ(apple.sources.size(), 1u);
  EXPECT_EQ(apple.sources[0].trial, "a_red_apple@20230921-120000");
  EXPECT_EQ(apple.sources[0].export_name, "it5000-export");
  EXPECT_EQ(apple.sources[0].path,
            "../outputs/magic3d-coarse/a_red_apple@20230921-120000/save/it5000-export/model.obj");
}

TEST_F(IngestThreestudio, OlderTrialIsUsedWhenTheNewerHasNoExport) {
  trial("magic3d-coarse", "a_red_apple@20231231-235959", "    prompt: a red apple\n", {});
  const ThreestudioSuite s = ingest_threestudio(options());
  EXPECT_EQ(entry(s, "a-red-apple").sources[0].trial, "a_red_apple@20230921-120000");
}

TEST_F(IngestThreestudio, PathsAreRelativeToTheSuiteFolder) {
  const ThreestudioSuite s = ingest_threestudio(options("suite.json"));
  const IngestedPrompt& robot = entry(s, "a-tiny-robot-s-head-beep-1");
  EXPECT_EQ(robot.sources[0].path, "outputs/mymethod/a_tiny_robot@20240101-000000/save/it1500-export/model.obj");
  EXPECT_TRUE(fs::is_regular_file(dir_ / robot.sources[0].path));
}

TEST_F(IngestThreestudio, BadTrialFoldersAreSkippedWithTheFolderAndReasonNamed) {
  const ThreestudioSuite s = ingest_threestudio(options());
  ASSERT_EQ(s.warnings.size(), 3u);
  const auto warned = [&](const std::string& folder, const std::string& reason) {
    for (const std::string& w : s.warnings)
      if (w.find(folder) != std::string::npos && w.find(reason) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warned("a_broken@20230922-000000", "no configs/parsed.yaml"));
  EXPECT_TRUE(warned("a_lonely_teapot@20240101-000000", "no export"));
  EXPECT_TRUE(warned("a_keyless@20240101-000000", "system.prompt_processor.prompt"));
}

TEST_F(IngestThreestudio, YamlQuotingIsUndone) {
  const ThreestudioSuite s = ingest_threestudio(options());
  const IngestedPrompt& robot = entry(s, "a-tiny-robot-s-head-beep-1");
  EXPECT_EQ(robot.prompt, "a \"tiny\" robot's head: beep, #1");
}

TEST_F(IngestThreestudio, SuiteFileHasTheDocumentedShape) {
  ThreestudioIngestOptions o = options();
  o.up = "+y";
  write_threestudio_suite(o);
  const nlohmann::json doc = nlohmann::json::parse(read(dir_ / "suites" / "suite.json"));
  EXPECT_EQ(doc["name"], "outputs");
  EXPECT_EQ(doc["description"], "ingested from a threestudio outputs folder by atlas-bench ingest");
  EXPECT_EQ(doc["paths_relative_to"], "suite");
  EXPECT_EQ(doc["ingested"]["tool"], "atlas-bench ingest threestudio");
  EXPECT_EQ(doc["ingested"]["experiments"], nlohmann::json({"magic3d-coarse", "mymethod"}));
  EXPECT_TRUE(doc["ingested"]["prompt_set"].is_null());
  ASSERT_EQ(doc["meshes"].size(), 3u);
  const nlohmann::json& apple = doc["meshes"][1];
  EXPECT_EQ(apple["id"], "a-red-apple");
  EXPECT_EQ(apple["prompt"], "a red apple");
  EXPECT_EQ(apple["up"], "+y");
  EXPECT_EQ(
      apple["sources"]["magic3d-coarse"],
      nlohmann::json({{"path", "../outputs/magic3d-coarse/a_red_apple@20230921-120000/save/it5000-export/model.obj"},
                      {"export", "it5000-export"},
                      {"trial", "a_red_apple@20230921-120000"}}));
}

TEST_F(IngestThreestudio, TheSuiteLoadsWithEveryMeshFoundEvenWhenReadAsAManifest) {
  write_threestudio_suite(options());
  const Suite suite = load_suite((dir_ / "suites" / "suite.json").string(), "/no/corpus", PathBase::kCorpus);
  ASSERT_EQ(suite.entries.size(), 3u);
  size_t sources = 0;
  for (const SuiteEntry& e : suite.entries) {
    EXPECT_EQ(e.error, "") << e.id;
    for (const SuiteSource& src : e.sources) {
      EXPECT_TRUE(fs::is_regular_file(src.path)) << src.path;
      EXPECT_EQ(src.up, "+z");
      ++sources;
    }
  }
  EXPECT_EQ(sources, 4u);
  EXPECT_EQ(suite.entries[0].sources[1].label, "mymethod");
}

TEST_F(IngestThreestudio, ExperimentWhoseNameCannotBeALabelIsSkipped) {
  trial("my method", "a_plum@20240101-000000", "    prompt: a plum\n", {"it1"});
  const ThreestudioSuite s = ingest_threestudio(options());
  EXPECT_EQ(s.entries.size(), 3u);
  bool warned = false;
  for (const std::string& w : s.warnings) warned |= w.find("my method") != std::string::npos;
  EXPECT_TRUE(warned);
}

// Issue 31 §8: a folder name that is not UTF-8 cannot be written into a suite exactly; a config
// that is a FIFO, or too large to be one, is named as such.
TEST_F(IngestThreestudio, HostileTrialFoldersAreSkippedWithTheirRealReason) {
  trial("magic3d-coarse", "a_plum\xff@20240101-000000", "    prompt: a plum\n", {"it1"});
  trial("magic3d-coarse", "a_pear@20240101-000000", "", {"it1"});
  const fs::path pear = outputs_ / "magic3d-coarse" / "a_pear@20240101-000000" / "configs";
  fs::create_directories(pear);
  ASSERT_EQ(::mkfifo((pear / "parsed.yaml").c_str(), 0600), 0);
  trial("magic3d-coarse", "a_fig@20240101-000000", "    prompt: a fig\n" + std::string(2 * 1024 * 1024, '#') + "\n",
        {"it1"});
  const ThreestudioSuite s = ingest_threestudio(options());
  EXPECT_EQ(s.entries.size(), 3u);  // none of the three
  std::string all;
  for (const std::string& w : s.warnings) all += w + "\n";
  EXPECT_NE(all.find("is not valid UTF-8, so a suite cannot name it exactly"), std::string::npos) << all;
  EXPECT_NE(all.find("configs/parsed.yaml is a FIFO (named pipe), not a regular file"), std::string::npos) << all;
  EXPECT_NE(all.find("a threestudio config may be at most 1048576 bytes"), std::string::npos) << all;
  EXPECT_TRUE(is_valid_utf8(all));
}

TEST_F(IngestThreestudio, TwoRunsWriteTheSameBytes) {
  write_threestudio_suite(options("suites/a.json"));
  write_threestudio_suite(options("suites/b.json"));
  const std::string a = read(dir_ / "suites" / "a.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read(dir_ / "suites" / "b.json"));
  write_threestudio_suite(options("suites/a.json"));
  EXPECT_EQ(a, read(dir_ / "suites" / "a.json"));
}

TEST_F(IngestThreestudio, PromptSetGivesIdsAndUnknownPromptsAreWarnedAbout) {
  write(dir_ / "set.json", R"({"name": "my-set", "prompts": [
      {"id": "owl", "prompt": "A Ceramic Owl: sitting   on a book"},
      {"id": "apple", "prompt": " a red apple"},
      {"id": "pear", "prompt": "a pear"}]})");
  ThreestudioIngestOptions o = options();
  o.prompt_set = load_prompt_set((dir_ / "set.json").string());
  const ThreestudioSuite s = ingest_threestudio(o);
  ASSERT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.entries[0].id, "a-tiny-robot-s-head-beep-1");
  EXPECT_EQ(s.entries[1].id, "apple");
  EXPECT_EQ(s.entries[2].id, "owl");
  EXPECT_EQ(s.entries[2].sources.size(), 2u);
  EXPECT_EQ(s.suite["ingested"]["prompt_set"], "my-set");
  bool robot_warned = false;
  for (const std::string& w : s.warnings)
    robot_warned |= w.find("robot's head") != std::string::npos && w.find("my-set") != std::string::npos;
  EXPECT_TRUE(robot_warned);
}

TEST_F(IngestThreestudio, SlugCollisionsGetNumberedSuffixes) {
  trial("mymethod", "a_cat@20240101-000000", "    prompt: a cat!\n", {"it1"});
  trial("mymethod", "a_cat_2@20240101-000000", "    prompt: a cat?\n", {"it1"});
  const ThreestudioSuite s = ingest_threestudio(options());
  EXPECT_EQ(entry(s, "a-cat").prompt, "a cat!");
  EXPECT_EQ(entry(s, "a-cat-2").prompt, "a cat?");
}

TEST_F(IngestThreestudio, MissingOutputsFolderIsAnErrorNamingIt) {
  ThreestudioIngestOptions o = options();
  o.outputs_dir = (dir_ / "nowhere").string();
  try {
    ingest_threestudio(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
  }
}

TEST_F(IngestThreestudio, FolderWithoutMeshesIsAnErrorGivingTheSkipReasons) {
  fs::create_directories(dir_ / "empty" / "exp" / "a@20240101-000000" / "configs");
  ThreestudioIngestOptions o = options();
  o.outputs_dir = (dir_ / "empty").string();
  try {
    ingest_threestudio(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no threestudio meshes"), std::string::npos) << what;
    EXPECT_NE(what.find("a@20240101-000000: no configs/parsed.yaml"), std::string::npos) << what;
  }
}

TEST_F(IngestThreestudio, AnExperimentFolderInsteadOfTheOutputsFolderGetsAHint) {
  ThreestudioIngestOptions o = options();
  o.outputs_dir = (outputs_ / "mymethod").string();
  try {
    ingest_threestudio(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is itself a trial folder"), std::string::npos) << e.what();
  }
}

TEST_F(IngestThreestudio, BadUpAxisIsABadArgument) {
  ThreestudioIngestOptions o = options();
  o.up = "up";
  EXPECT_THROW(ingest_threestudio(o), std::invalid_argument);
}

TEST(ThreestudioTrial, TimestampIsTheTextAfterTheLastAtWhenOfThreestudiosForm) {
  EXPECT_EQ(trial_timestamp("a_cat@home@20230921-153012"), "20230921-153012");
  EXPECT_EQ(trial_timestamp("a_cat"), "");
  EXPECT_EQ(trial_timestamp("a_cat@yesterday"), "");
}

TEST(PromptSlug, LowercaseDashesTrimmedAndAtMostSixtyCharacters) {
  EXPECT_EQ(prompt_slug("  A DSLR photo of a cat: sitting!  "), "a-dslr-photo-of-a-cat-sitting");
  const std::string slug = prompt_slug(std::string(58, 'a') + " b c d");
  EXPECT_EQ(slug, std::string(58, 'a') + "-b");
  EXPECT_EQ(prompt_slug(std::string(59, 'a') + " b"), std::string(59, 'a'));  // no dash left at the cut
  EXPECT_EQ(prompt_slug("?!"), "prompt");
  std::set<std::string> taken{"a-cat", "a-cat-2"};
  EXPECT_EQ(unique_slug("a-cat", taken), "a-cat-3");
  EXPECT_EQ(taken.count("a-cat-3"), 1u);
}

class PromptSetFile : public IngestThreestudio {};

TEST_F(PromptSetFile, MissingFieldIsAnErrorNamingTheFileAndTheField) {
  write(dir_ / "bad.json", R"({"prompts": [{"id": "a", "prompt": "x"}, {"prompt": "y"}]})");
  try {
    load_prompt_set((dir_ / "bad.json").string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
    EXPECT_NE(what.find("prompts[1]"), std::string::npos) << what;
    EXPECT_NE(what.find("\"id\""), std::string::npos) << what;
  }
}

TEST_F(PromptSetFile, SamePromptTwiceIsAnError) {
  write(dir_ / "dup.json", R"({"prompts": [{"id": "a", "prompt": "A cat"}, {"id": "b", "prompt": "a  cat"}]})");
  EXPECT_THROW(load_prompt_set((dir_ / "dup.json").string()), std::runtime_error);
}

TEST_F(PromptSetFile, NameDefaultsToTheStem) {
  write(dir_ / "figures.json", R"({"prompts": [{"id": "a", "prompt": "A cat", "library_index": 3}]})");
  const PromptSet set = load_prompt_set((dir_ / "figures.json").string());
  EXPECT_EQ(set.name, "figures");
  ASSERT_NE(find_set_prompt(set, "  a CAT "), nullptr);
  EXPECT_EQ(find_set_prompt(set, "  a CAT ")->id, "a");
  EXPECT_EQ(find_set_prompt(set, "a dog"), nullptr);
}

TEST(NormalizedPrompt, TrimsCollapsesWhitespaceAndLowercases) {
  EXPECT_EQ(normalized_prompt("  A\tDSLR\n photo  "), "a dslr photo");
  EXPECT_EQ(normalized_prompt(""), "");
}

}  // namespace
}  // namespace atlas
