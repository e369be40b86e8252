#include "engine/io/regular_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sys/stat.h>

#include "engine/io/file_error.h"

namespace atlas {
namespace {

/// What a file that is not a regular one is, for a message.
std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISCHR(mode)) return "is a character device, not a regular file";
  if (S_ISBLK(mode)) return "is a block device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

/// Why open(2) failed, in words that name the real cause.
std::string open_failure(const std::string& path, int error) {
  struct stat link;
  if (error == ENOENT && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
    return "is a symbolic link to a file that does not exist";
  if (error == ENOENT) return "no such file";
  if (error == ELOOP) return "is a loop of symbolic links (or a chain too long to follow)";
  if (error == ENXIO) return "is a socket, not a regular file";
  if (error == EACCES) return "permission denied";
  if (error == ENOTDIR) return "no such file (a part of its path is not a folder)";
  if (error == ENAMETOOLONG) return "its name is too long";
  return std::string("cannot be opened: ") + std::strerror(error);
}

}  // namespace

RegularFile::RegularFile(RegularFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_), size_(other.size_) {
  other.fd_ = -1;
}

RegularFile::~RegularFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RegularFile::read_all(uintmax_t limit) const {
  if (size_ > limit)
    throw FileError(path_, "is " + std::to_string(size_) + " bytes, over the limit of " + std::to_string(limit) +
                               " bytes for this kind of file");
  return read_prefix(size_);
}

std::string RegularFile::read_prefix(uintmax_t n) const {
  std::string bytes;
  bytes.resize(static_cast<size_t>(std::min(n, size_)));
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::pread(fd_, bytes.data() + got, bytes.size() - got, static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path_, std::string("cannot be read: ") + std::strerror(errno));
    if (n == 0) break;  // shrank since it was opened
    got += static_cast<size_t>(n);
  }
  bytes.resize(got);
  return bytes;
}

std::FILE* RegularFile::release_as_stdio() {
  std::FILE* f = ::fdopen(fd_, "rb");
  if (f == nullptr) throw FileError(path_, std::string("cannot be read: ") + std::strerror(errno));
  fd_ = -1;
  return f;
}

RegularFile open_regular_file(const std::string& path) {
  if (path.empty()) throw FileError(path, "no file name given");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw FileError(path, open_failure(path, errno));
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int error = errno;
    ::close(fd);
    throw FileError(path, std::string("cannot be read: ") + std::strerror(error));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(path, kind_of(st.st_mode));
  }
  // Reads of a regular file never block; the flag is cleared so stdio sees an ordinary stream.
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return RegularFile(path, fd, static_cast<uintmax_t>(st.st_size));
}

std::string read_regular_file(const std::string& path, uintmax_t limit, const std::string& what) {
  const RegularFile file = open_regular_file(path);
  if (file.size() > limit)
    throw FileError(path, "is " + std::to_string(file.size()) + " bytes; a " + what + " may be at most " +
                              std::to_string(limit) + " bytes");
  return file.read_all(limit);
}

}  // namespace atlas
