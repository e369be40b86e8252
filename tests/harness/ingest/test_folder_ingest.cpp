// `ingest folder` on fake generator folders made here: GLB, OBJ and PLY files, sidecar prompts, a
// prompt map (CSV and JSON), odd file names, ids made unique, the generator's up axis, a suite
// that load_suite reads back, the same bytes twice, and the errors.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/file_error.h"
#include "harness/ingest/folder_ingest.h"
#include "harness/ingest/generator_axes.h"
#include "harness/ingest/prompt_map.h"
#include "harness/run/suite.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class IngestFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-folder-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    const std::string tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    // TRELLIS's folder: GLBs (their bytes do not matter to ingest), a sidecar prompt, an odd name.
    write(dir_ / "trellis" / "chair.glb", "glTF");
    write(dir_ / "trellis" / "table.glb", "glTF");
    write(dir_ / "trellis" / "table.txt", "  a wooden\n table,  with four legs \n");
    write(dir_ / "trellis" / "Odd Name (1).glb", "glTF");
    write(dir_ / "trellis" / ".hidden.glb", "glTF");
    write(dir_ / "trellis" / "README.md", "not a mesh");
    // Our own method's folder: OBJ and PLY; two stems that make the same id; a stem used twice.
    write(dir_ / "mine" / "chair.obj", tetra);
    write(dir_ / "mine" / "table.ply", "ply\n");
    write(dir_ / "mine" / "a_b.obj", tetra);
    write(dir_ / "mine" / "a-b.obj", tetra);
    write(dir_ / "mine" / "table.stl", "solid\n");
    write(dir_ / "prompts.csv", "name,prompt,seed\nchair.glb,\"a chair, red\",0\na_b,\"an \"\"a b\"\"\",1\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  FolderIngestOptions options() const {
    FolderIngestOptions o;
    FolderSource trellis, mine;
    trellis.dir = (dir_ / "trellis").string();
    trellis.generator = "trellis";
    mine.dir = (dir_ / "mine").string();
    mine.label = "my-method";
    mine.extent = 1.0;
    o.sources = {trellis, mine};
    o.suite_path = (dir_ / "suites" / "mixed.json").string();
    o.prompt_map = load_prompt_map((dir_ / "prompts.csv").string());
    o.prompt_map_path = (dir_ / "prompts.csv").string();
    return o;
  }

  fs::path dir_;
};

TEST_F(IngestFolder, OneSourcePerFolderAndOneEntryPerStem) {
  const FolderSuite built = write_folder_suite(options());
  EXPECT_EQ(built.entries, 5u);  // a-b, a_b, chair, Odd Name (1), table
  EXPECT_EQ(built.meshes, 7u);
  const nlohmann::json doc = nlohmann::json::parse(read(dir_ / "suites" / "mixed.json"));
  std::map<std::string, nlohmann::json> by_id;
  for (const nlohmann::json& e : doc["meshes"]) by_id[e["id"]] = e;
  ASSERT_EQ(by_id.size(), 5u);
  // Ids: the stem made an id; two stems that make the same one are told apart.
  EXPECT_TRUE(by_id.count("a-b") && by_id.count("a-b-2") && by_id.count("odd-name-1"));
  // Prompts: sidecar first (whitespace collapsed), then the map (by file name, then stem, CSV
  // quoting kept), then the file name.
  EXPECT_EQ(by_id["table"]["prompt"], "a wooden table, with four legs");
  EXPECT_EQ(by_id["table"]["prompt_from"], "sidecar");
  EXPECT_EQ(by_id["chair"]["prompt"], "a chair, red");
  EXPECT_EQ(by_id["chair"]["prompt_from"], "prompt map");
  EXPECT_EQ(by_id["odd-name-1"]["prompt"], "Odd Name (1)");
  EXPECT_EQ(by_id["odd-name-1"]["prompt_from"], "file name");
  // Sources: both folders' chairs in one entry, the generator's axis for TRELLIS, +z for ours.
  const nlohmann::json& chair = by_id["chair"]["sources"];
  ASSERT_TRUE(chair.contains("trellis") && chair.contains("my-method"));
  EXPECT_EQ(chair["trellis"]["up"], "+y");
  EXPECT_EQ(chair["my-method"]["up"], "+z");
  EXPECT_EQ(chair["my-method"]["extent"], 1.0);
  EXPECT_EQ(chair["trellis"]["path"], "../trellis/chair.glb");  // relative to the suite's folder
  // The second file of one stem in a folder is skipped with a warning; so are hidden files and
  // other formats.
  EXPECT_EQ(by_id["table"]["sources"].size(), 2u);
  bool warned = false;
  for (const std::string& w : built.warnings) warned |= w.find("table.stl") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_EQ(doc["ingested"]["sources"][0]["generator"], "trellis");
  // load_suite reads it back: every source resolves to an existing file with its axis.
  const Suite suite = load_suite((dir_ / "suites" / "mixed.json").string(), "");
  ASSERT_EQ(suite.entries.size(), 5u);
  for (const SuiteEntry& e : suite.entries) {
    EXPECT_TRUE(e.error.empty()) << e.error;
    for (const SuiteSource& s : e.sources) EXPECT_TRUE(fs::exists(s.path)) << s.path;
  }
  // The same folders give the same bytes.
  const std::string first = read(dir_ / "suites" / "mixed.json");
  write_folder_suite(options());
  EXPECT_EQ(read(dir_ / "suites" / "mixed.json"), first);
}

TEST_F(IngestFolder, APatternAndAJsonPromptMap) {
  FolderIngestOptions o = options();
  o.sources.resize(1);
  o.pattern = "*.glb";
  write(dir_ / "prompts.json", R"j({"Odd Name (1)": "an odd object"})j");
  o.prompt_map = load_prompt_map((dir_ / "prompts.json").string());
  const FolderSuite built = ingest_folders(o);
  ASSERT_EQ(built.entries, 3u);
  EXPECT_EQ(built.suite["meshes"][0]["id"], "odd-name-1");  // stems in byte order: 'O' before 'c'
  EXPECT_EQ(built.suite["meshes"][0]["prompt"], "an odd object");
}

TEST_F(IngestFolder, BadOptionsAndFilesAreErrorsThatNameThem) {
  FolderIngestOptions o = options();
  o.sources[0].generator = "dreamgen";
  EXPECT_THROW(ingest_folders(o), std::invalid_argument);
  o = options();
  o.sources[1].label = "trellis";
  EXPECT_THROW(ingest_folders(o), std::invalid_argument);
  o = options();
  o.sources[0].up = "sideways";
  EXPECT_THROW(ingest_folders(o), std::invalid_argument);
  o = options();
  o.pattern = "*.fbx";
  try {
    ingest_folders(o);
    FAIL() << "no meshes was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no mesh files found matching '*.fbx'"), std::string::npos) << e.what();
  }
  o = options();
  o.sources[0].dir = (dir_ / "missing").string();
  EXPECT_THROW(ingest_folders(o), std::runtime_error);
  write(dir_ / "bad.csv", "file,prompt\nchair,x\n");
  try {
    load_prompt_map((dir_ / "bad.csv").string());
    FAIL() << "a CSV without a name column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv: the header row has no 'name' column"), std::string::npos)
        << e.what();
  }
  write(dir_ / "open.csv", "name,prompt\nchair,\"never closed\n");
  EXPECT_THROW(load_prompt_map((dir_ / "open.csv").string()), std::runtime_error);
  write(dir_ / "twice.csv", "name,prompt\nchair,a\nchair,b\n");
  EXPECT_THROW(load_prompt_map((dir_ / "twice.csv").string()), std::runtime_error);
  EXPECT_THROW(load_prompt_map((dir_ / "prompts.yaml").string()), std::runtime_error);
}

TEST(GeneratorAxes, EachKnownGeneratorHasAnAxis) {
  EXPECT_EQ(generator_axes("trellis").up, "+y");
  EXPECT_EQ(generator_axes("sf3d").up, "+y");
  EXPECT_EQ(generator_axes("shap-e").up, "+z");
  EXPECT_EQ(generator_axes("triposr").up, "+z");
  EXPECT_EQ(generator_axes("threestudio").up, "+z");
  EXPECT_THROW(generator_axes("zero123"), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
