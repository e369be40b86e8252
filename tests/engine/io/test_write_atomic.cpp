// Durable, whole writes: a failed rename keeps the old file and leaves no temporary; temporaries
// of killed processes are cleaned up by the next write to the same path.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

class WriteAtomic : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("atlas-write-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    set_rename_function(nullptr);
    fs::remove_all(dir_);
  }
  std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::vector<std::string> names() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string host() {
    char name[256] = {0};
    ::gethostname(name, sizeof name - 1);
    return name;
  }
  fs::path dir_;
};

int failing_rename(const char*, const char*) {
  errno = EIO;
  return -1;
}

TEST_F(WriteAtomic, WritesWholeAndLeavesNoTemporary) {
  const std::string path = (dir_ / "a.json").string();
  write_file_atomic(path, "first");
  write_file_atomic(path, "second, longer");
  EXPECT_EQ(read(path), "second, longer");
  EXPECT_EQ(names(), std::vector<std::string>{"a.json"});
}

TEST_F(WriteAtomic, AFailedRenameKeepsTheOldFileAndNoTemporary) {
  const std::string path = (dir_ / "a.json").string();
  write_file_atomic(path, "old");
  set_rename_function(&failing_rename);
  try {
    write_file_atomic(path, "new");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(EIO)), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(path), "old");
  EXPECT_EQ(names(), std::vector<std::string>{"a.json"});
}

TEST_F(WriteAtomic, TemporariesOfKilledProcessesAreRemovedOnTheNextWrite) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // now a process that is gone
  const std::string path = (dir_ / "a.json").string();
  const std::string dead = "a.json.tmp." + host() + "." + std::to_string(child) + ".0";
  const std::string live = "a.json.tmp." + host() + "." + std::to_string(::getpid()) + ".999";
  const std::string elsewhere = "a.json.tmp.another-host.1.0";
  const std::string other_file = "b.json.tmp." + host() + "." + std::to_string(child) + ".0";
  for (const std::string& n : {dead, live, elsewhere, other_file}) std::ofstream(dir_ / n) << "complete";
  write_file_atomic(path, "x");
  const std::vector<std::string> left = names();
  EXPECT_EQ(std::count(left.begin(), left.end(), dead), 0);        // killed before its rename: removed
  EXPECT_EQ(std::count(left.begin(), left.end(), live), 1);        // may be in flight: kept
  EXPECT_EQ(std::count(left.begin(), left.end(), elsewhere), 1);   // another host's: cannot tell, kept
  EXPECT_EQ(std::count(left.begin(), left.end(), other_file), 1);  // another path's: not ours to judge here
}

}  // namespace
}  // namespace atlas
