// A test's own folder under the system's temporary directory, removed with everything in it when
// the object goes (for a function-level static: when the test program exits).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace atlas::test {

/// temp/atlas-<tag>-<pid>, created empty; removed on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : path_(std::filesystem::temp_directory_path() / ("atlas-" + tag + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  /// The folder.
  const std::filesystem::path& path() const { return path_; }
  /// A path inside it.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace atlas::test
