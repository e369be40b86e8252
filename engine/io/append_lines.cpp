#include "engine/io/append_lines.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/file.h>
#include <sys/stat.h>
#include <system_error>

#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

// Closes a descriptor (and so drops its lock) on every way out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// Whether the file behind `fd` is empty or its last byte is a newline.
bool ends_whole(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size == 0) return true;
  char last = 0;
  return ::pread(fd, &last, 1, st.st_size - 1) == 1 && last == '\n';
}

}  // namespace

void append_lines(const std::string& path, const std::vector<std::string>& lines) {
  make_parent_folders(path);
  const Descriptor d{::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644)};
  if (d.fd < 0) throw std::runtime_error(path + ": cannot open for appending (" + std::strerror(errno) + ")");
  while (::flock(d.fd, LOCK_EX) != 0)
    if (errno != EINTR) throw std::runtime_error(path + ": cannot lock (" + std::strerror(errno) + ")");
  std::string text = ends_whole(d.fd) ? "" : "\n";
  for (const std::string& line : lines) {
    if (line.find('\n') != std::string::npos) throw std::invalid_argument(path + ": a record holds a newline");
    text += line + '\n';
  }
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(d.fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(path + ": append failed (" + std::strerror(errno) + ")");
    done += size_t(n);
  }
  if (::fsync(d.fd) != 0) throw std::runtime_error(path + ": cannot flush (" + std::strerror(errno) + ")");
}

std::vector<std::string> read_complete_lines(const std::string& path, int* cut) {
  if (cut) *cut = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
    lines.push_back(text.substr(start, nl - start));
  if (start < text.size() && cut) *cut = 1;
  return lines;
}

}  // namespace atlas
