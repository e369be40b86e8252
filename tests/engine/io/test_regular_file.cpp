// Files are opened without blocking and checked on the descriptor: a FIFO, a device, a folder, a
// link loop or a missing file each gets its own message at once; a size limit names itself.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "engine/io/file_error.h"
#include "engine/io/regular_file.h"
#include "tests/support/scratch_dir.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

std::string problem_of(const std::string& path) {
  try {
    (void)open_regular_file(path);
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path);
    return e.problem();
  }
  return "";
}

TEST(RegularFile, EveryKindOfNonFileGetsItsOwnMessageAtOnce) {
  const test::ScratchDir dir("regular-file");
  ASSERT_EQ(::mkfifo(dir.file("fifo").c_str(), 0600), 0);
  fs::create_symlink(dir.file("b"), dir.file("a"));
  fs::create_symlink(dir.file("a"), dir.file("b"));
  fs::create_symlink(dir.file("gone"), dir.file("dangling"));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(problem_of(dir.file("fifo")), "is a FIFO (named pipe), not a regular file");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);  // no writer, no wait
  EXPECT_EQ(problem_of("/dev/null"), "is a character device, not a regular file");
  EXPECT_EQ(problem_of(dir.path().string()), "is a directory, not a file");
  EXPECT_NE(problem_of(dir.file("a")).find("loop of symbolic links"), std::string::npos);
  EXPECT_EQ(problem_of(dir.file("dangling")), "is a symbolic link to a file that does not exist");
  EXPECT_EQ(problem_of(dir.file("missing")), "no such file");
}

TEST(RegularFile, ReadsWholeAndRefusesPastItsLimit) {
  const test::ScratchDir dir("regular-read");
  std::ofstream(dir.file("f"), std::ios::binary) << "0123456789";
  EXPECT_EQ(read_regular_file(dir.file("f")), "0123456789");
  EXPECT_EQ(open_regular_file(dir.file("f")).read_prefix(4), "0123");
  try {
    read_regular_file(dir.file("f"), 5, "prompt file");
    FAIL() << "no error past the limit";
  } catch (const FileError& e) {
    EXPECT_EQ(e.problem(), "is 10 bytes; a prompt file may be at most 5 bytes");
  }
}

}  // namespace
}  // namespace atlas
