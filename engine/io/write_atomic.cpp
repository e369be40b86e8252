#include "engine/io/write_atomic.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <sys/stat.h>
#include <system_error>

namespace atlas {
namespace {

// This host's short name, for temporary names that stay unique on a shared file system.
std::string host_name() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  return name;
}

const std::string& this_host() {
  static const std::string host = host_name();
  return host;
}

std::atomic<RenameFunction> rename_function{&std::rename};

/// Removes "<path>.tmp.<this host>.<pid>.<n>" files left by processes of this host that are gone
/// (killed between writing and renaming); those of live processes may be in flight and stay.
void remove_stale_temporaries(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".tmp." + this_host() + ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    const std::string pid_text = rest.substr(0, dot);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(pid_text);
    if (pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) != 0 && errno == ESRCH) fs::remove(it->path(), ec);
  }
}

/// Writes all of `contents` to the new file `tmp` and flushes it to the disk.
bool write_and_sync(const std::string& tmp, const std::string& contents) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += size_t(n);
  }
  const bool ok = done == contents.size() && ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

/// Flushes a directory's entries (a rename into it) to the disk.
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string temporary_name_for(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + ".tmp." + this_host() + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}

void make_parent_folders(const std::string& path) {
  const std::filesystem::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    std::filesystem::create_directories(target.parent_path(), ec);
    if (ec) throw std::runtime_error(path + ": cannot create directory: " + ec.message());
  }
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  make_parent_folders(path);
  remove_stale_temporaries(target);
  const std::string tmp = temporary_name_for(path);
  if (!write_and_sync(tmp, contents)) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": write failed (" + why + ")");
  }
  if (rename_function.load()(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot move the finished file into place (" + why + ")");
  }
  sync_directory(target.parent_path());
}

RenameFunction set_rename_function(RenameFunction f) { return rename_function.exchange(f ? f : &std::rename); }

}  // namespace atlas
