// Appends that a crash cannot turn into a half record: cut-off lines stay alone and unread.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "engine/io/append_lines.h"
#include "reports/judgments.h"
#include "tests/support/scratch_dir.h"

namespace atlas {
namespace {

/// `name` in the test program's scratch folder, not yet there.
std::string fresh_path(const std::string& name) {
  static const test::ScratchDir dir("append");
  const std::string p = dir.file(name);
  std::filesystem::remove(p);
  return p;
}

TEST(AppendLines, CutOffLineIsNeverJoinedToTheNextRecord) {
  const std::string path = fresh_path("judgments.jsonl");
  const Judgment j{"p1", "a/m", "b/m", "overall", "left", "test", "", "2026-12-17T00:00:00Z", ""};
  append_judgments(path, {j});
  {  // a writer killed mid-line: half a record, no newline
    std::ofstream out(path, std::ios::app | std::ios::binary);
    out << judgment_line(j).substr(0, 30);
  }
  JudgmentsFile read = read_judgments(path);
  EXPECT_EQ(read.judgments.size(), 1u);
  ASSERT_EQ(read.rejected.size(), 1u);
  EXPECT_NE(read.rejected[0].find("cut-off"), std::string::npos);
  Judgment k = j;
  k.prompt = "p2";
  append_judgments(path, {k});
  read = read_judgments(path);
  ASSERT_EQ(read.judgments.size(), 2u);  // the new record stayed whole
  EXPECT_EQ(read.judgments[1].prompt, "p2");
  ASSERT_EQ(read.rejected.size(), 1u);  // the cut line alone, rejected
  EXPECT_NE(read.rejected[0].find(":2:"), std::string::npos) << read.rejected[0];
}

TEST(AppendLines, WholeLinesFollowOneAnotherWithoutBlankLines) {
  const std::string path = fresh_path("plain.jsonl");
  append_lines(path, {"a", "b"});
  append_lines(path, {"c"});
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "a\nb\nc\n");
}

TEST(AppendLines, LaterRecordReplacesTheSameKey) {
  const std::string path = fresh_path("replace.jsonl");
  Judgment j{"p1", "a/m", "b/m", "overall", "left", "test", "", "", ""};
  append_judgments(path, {j});
  j.winner = "right";
  append_judgments(path, {j});
  const JudgmentsFile read = read_judgments(path);
  ASSERT_EQ(read.judgments.size(), 1u);
  EXPECT_EQ(read.judgments[0].winner, "right");
}

TEST(AppendLines, RefusesARecordWithANewline) {
  EXPECT_THROW(append_lines(fresh_path("bad.jsonl"), {"a\nb"}), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
