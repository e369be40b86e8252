// Suites and rows: sources and paths as the file gives them, errors that name the file and the
// entry, and shards that split the rows into disjoint parts covering them all.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "harness/run/benchmark_rows.h"
#include "harness/run/suite.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::string write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("atlas-suite-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Suite, EntriesWithAPathOrSources) {
  const fs::path dir = temp_dir("sources");
  const std::string path = write_file(dir, "s.json", R"({
    "name": "demo", "methods": ["baseline"], "metrics": ["trd"], "normalize_extent": 1.5,
    "metric_params": {"trd": {"T": 1.0}},
    "meshes": [
      {"id": "a", "prompt": "an owl", "path": "a.obj", "up": "+y"},
      {"id": "b", "prompt": "a cat", "sources": {"zeta": "gen/z.obj", "alpha": {"path": "/abs/x.ply", "up": "-y", "extent": 2}}}
    ]})");
  const Suite s = load_suite(path, "/corpus");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.methods, std::vector<std::string>{"baseline"});
  EXPECT_EQ(s.metrics, std::vector<std::string>{"trd"});
  EXPECT_EQ(s.metric_params["trd"]["T"], 1.0);
  EXPECT_EQ(s.sha256.size(), 64u);
  ASSERT_EQ(s.entries.size(), 2u);
  ASSERT_EQ(s.entries[0].sources.size(), 1u);
  EXPECT_EQ(s.entries[0].sources[0].label, "given");
  EXPECT_EQ(s.entries[0].sources[0].path, (dir / "a.obj").string());
  EXPECT_EQ(s.entries[0].sources[0].up, "+y");
  EXPECT_EQ(s.entries[0].sources[0].extent, 1.5);
  ASSERT_EQ(s.entries[1].sources.size(), 2u);
  EXPECT_EQ(s.entries[1].sources[0].label, "alpha");  // sorted by label
  EXPECT_EQ(s.entries[1].sources[0].path, "/abs/x.ply");
  EXPECT_EQ(s.entries[1].sources[0].up, "-y");
  EXPECT_EQ(s.entries[1].sources[0].extent, 2.0);
  EXPECT_EQ(s.entries[1].sources[1].path, (dir / "gen/z.obj").string());
  fs::remove_all(dir);
}

TEST(Suite, CorpusPathsAndBadEntries) {
  const fs::path dir = temp_dir("bad");
  const std::string path = write_file(dir, "s.json", R"({"paths_relative_to": "corpus", "meshes": [
      {"id": "ok", "path": "m/ok.off"},
      {"id": "ok", "path": "m/again.off"},
      {"id": "no mesh here"},
      {"id": "empty"},
      {"id": "bad-label", "sources": {"a/b": "x.obj"}},
      7
    ]})");
  const Suite s = load_suite(path, "/corpus");
  ASSERT_EQ(s.entries.size(), 6u);
  EXPECT_EQ(s.entries[0].sources[0].path, "/corpus/m/ok.off");
  EXPECT_TRUE(s.entries[0].error.empty());
  EXPECT_NE(s.entries[1].error.find("used by an earlier entry"), std::string::npos);
  EXPECT_EQ(s.entries[1].id, "entry-1");  // a duplicate never overwrites the first's record
  EXPECT_NE(s.entries[2].error.find("no mesh here"), std::string::npos);
  EXPECT_NE(s.entries[3].error.find("has no mesh"), std::string::npos);
  EXPECT_NE(s.entries[4].error.find("a/b"), std::string::npos);
  EXPECT_NE(s.entries[5].error.find("not an object"), std::string::npos);
  for (const SuiteEntry& e : s.entries) {
    EXPECT_TRUE(is_store_name(e.id)) << e.id;
    if (!e.error.empty()) {
      EXPECT_EQ(e.error.find(path), 0u) << e.error;
    }
  }
  EXPECT_THROW(load_suite((dir / "none.json").string(), "/corpus"), std::invalid_argument);
  EXPECT_THROW(load_suite(write_file(dir, "t.json", R"({"meshes": {}})"), "/corpus"), std::invalid_argument);
  EXPECT_THROW(load_suite(write_file(dir, "u.json", "{"), "/corpus"), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Suite, AnEntryMayResolveItsPathsAgainstTheOtherBase) {
  const fs::path dir = temp_dir("entry-base");
  const Suite s = load_suite(write_file(dir, "s.json", R"({"paths_relative_to": "corpus", "meshes": [
      {"id": "c", "path": "m/c.off"},
      {"id": "s", "path": "shapes/s.obj", "paths_relative_to": "suite"},
      {"id": "x", "path": "x.obj", "paths_relative_to": "elsewhere"}]})"),
                             "/corpus");
  ASSERT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.entries[0].sources[0].path, "/corpus/m/c.off");
  EXPECT_EQ(s.entries[1].sources[0].path, (dir / "shapes/s.obj").string());
  EXPECT_NE(s.entries[2].error.find("entry 'x' \"paths_relative_to\" must be"), std::string::npos)
      << s.entries[2].error;
  fs::remove_all(dir);
}

TEST(Suite, AnEntrysKindIsKeptAndABadOneIsTheEntrysError) {
  const fs::path dir = temp_dir("kind");
  const Suite s = load_suite(write_file(dir, "s.json", R"({"meshes": [
      {"id": "f", "path": "f.obj", "kind": "figure"},
      {"id": "n", "path": "n.obj"},
      {"id": "b", "path": "b.obj", "kind": 3}]})"),
                             "/corpus");
  ASSERT_EQ(s.entries.size(), 3u);
  EXPECT_EQ(s.entries[0].kind, "figure");
  EXPECT_TRUE(s.entries[1].kind.empty());
  EXPECT_TRUE(s.entries[1].error.empty());
  EXPECT_NE(s.entries[2].error.find("entry 'b' \"kind\" must be a non-empty string"), std::string::npos)
      << s.entries[2].error;
  fs::remove_all(dir);
}

TEST(Suite, TallyResolvesBesideTheSuiteEvenForCorpusPaths) {
  const fs::path dir = temp_dir("tally");
  const Suite none = load_suite(write_file(dir, "n.json", R"({"meshes": [{"path": "a.obj"}]})"), "/corpus");
  EXPECT_TRUE(none.tally.empty());
  const Suite s = load_suite(
      write_file(dir, "s.json",
                 R"({"paths_relative_to": "corpus", "tally": "trials/user_study.csv", "meshes": [{"path": "a.obj"}]})"),
      "/corpus");
  EXPECT_EQ(s.tally, (dir / "trials/user_study.csv").string());
  EXPECT_EQ(s.entries[0].sources[0].path, "/corpus/a.obj");
  const Suite abs = load_suite(write_file(dir, "a.json", R"({"tally": "/data/t.csv", "meshes": []})"), "/corpus");
  EXPECT_EQ(abs.tally, "/data/t.csv");
  for (const char* bad : {R"({"tally": 3, "meshes": []})", R"({"tally": "", "meshes": []})"}) {
    try {
      load_suite(write_file(dir, "b.json", bad), "/corpus");
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("b.json: \"tally\""), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(Rows, ShardsAreDisjointAndCoverEveryRow) {
  const fs::path dir = temp_dir("rows");
  const std::string path = write_file(dir, "s.json", R"({"meshes": [
      {"id": "a", "path": "a.obj"}, {"id": "b", "sources": {"x": "b1.obj", "y": "b2.obj"}}, {"id": "c"}]})");
  const Suite s = load_suite(path, "/corpus");
  const std::vector<BenchmarkRow> rows = benchmark_rows(s, {"baseline", "atlas3d"});
  ASSERT_EQ(rows.size(), 8u);  // a: 1 source, b: 2, c: unusable (one row per method)
  EXPECT_EQ(rows[0].method, "baseline");
  EXPECT_EQ(rows[1].method, "atlas3d");
  EXPECT_EQ(rows[2].source_label, "x");
  EXPECT_EQ(rows[6].source, nullptr);
  EXPECT_EQ(rows[6].source_label, "given");
  for (int n : {1, 2, 3, 5, 8, 11}) {
    std::multiset<size_t> seen;
    for (int k = 1; k <= n; ++k)
      for (const BenchmarkRow& r : shard_rows(rows, Shard{k, n})) seen.insert(r.index);
    EXPECT_EQ(seen.size(), rows.size()) << n;
    for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(seen.count(i), 1u) << n;
  }
  EXPECT_EQ(parse_shard("2/4").k, 2);
  EXPECT_EQ(parse_shard("2/4").n, 4);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/2x", "-1/2"})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace atlas
