// Opening the files a run reads (meshes, the files they refer to, suites, prompt files, configs)
// so that none can hang it or make it read something that is not a file: the open never blocks
// (a FIFO or a terminal would wait forever for a writer), and what was opened is checked on the
// open descriptor itself, so a name swapped after a check cannot slip through.
#pragma once

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

namespace atlas {

/// An open, readable regular file; closes its descriptor when it goes.
class RegularFile {
 public:
  RegularFile(RegularFile&& other) noexcept;
  RegularFile& operator=(RegularFile&&) = delete;
  RegularFile(const RegularFile&) = delete;
  ~RegularFile();

  /// The file's size in bytes when it was opened.
  uintmax_t size() const { return size_; }
  /// The whole file (from the start), at most `limit` bytes; throws FileError naming the file and
  /// the limit when it is larger, or when a read fails.
  std::string read_all(uintmax_t limit = std::numeric_limits<uintmax_t>::max()) const;
  /// The first `n` bytes of the file (fewer when it is shorter).
  std::string read_prefix(uintmax_t n) const;
  /// The descriptor as a stdio stream ("rb"), which then owns it.
  std::FILE* release_as_stdio();

 private:
  friend RegularFile open_regular_file(const std::string& path);
  RegularFile(std::string path, int fd, uintmax_t size) : path_(std::move(path)), fd_(fd), size_(size) {}
  std::string path_;
  int fd_ = -1;
  uintmax_t size_ = 0;
};

/// Opens `path` for reading without blocking and checks that it is a regular file. Throws FileError
/// naming the file and what it is instead: missing, a dangling or looping symbolic link, a
/// directory, a FIFO, a device, a socket, or unreadable.
RegularFile open_regular_file(const std::string& path);

/// The bytes of the regular file `path`, at most `limit` of them (FileError naming the limit when
/// it is larger; `what` names the file's role in that message, e.g. "prompt file").
std::string read_regular_file(const std::string& path, uintmax_t limit = std::numeric_limits<uintmax_t>::max(),
                              const std::string& what = "file");

/// The bytes in a megabyte, for size limits in messages.
constexpr uintmax_t kMegabyte = 1024 * 1024;

}  // namespace atlas
