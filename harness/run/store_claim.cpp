#include "harness/run/store_claim.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <sys/file.h>

#include "engine/io/json_text.h"
#include "engine/io/read_json.h"
#include "engine/io/text_excerpt.h"
#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

/// A lock file's descriptor, opened (created) for flock.
int open_lock(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot open the store's lock: " + std::strerror(errno));
  return fd;
}

/// flock(2), retried when a signal interrupts it.
int lock(int fd, int how) {
  int r;
  do r = ::flock(fd, how);
  while (r != 0 && errno == EINTR);
  return r;
}

/// The exclusive lock on STORE/.lock, for the check-and-write step.
class CheckLock {
 public:
  explicit CheckLock(const fs::path& path) : fd_(open_lock(path)) {
    if (lock(fd_, LOCK_EX) != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error(path.string() +
                               ": cannot lock the store (is its file system's locking on?): " + std::strerror(error));
    }
  }
  ~CheckLock() { ::close(fd_); }  // closing releases the lock
  CheckLock(const CheckLock&) = delete;
  CheckLock& operator=(const CheckLock&) = delete;

 private:
  int fd_;
};

/// Whether the store holds any item record.
bool holds_items(const fs::path& root) {
  std::error_code ec;
  const fs::path items = root / "items";
  if (!fs::is_directory(items, ec)) return false;
  for (auto it = fs::recursive_directory_iterator(items, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec) && it->path().extension() == ".json") return true;
  return false;
}

/// `v` as a short text for a message.
std::string shown(const nlohmann::json& v) { return quoted_excerpt(json_text(v, -1), 60); }

void differ(const nlohmann::json& a, const nlohmann::json& b, const std::string& at, std::vector<std::string>& out,
            size_t limit) {
  if (out.size() >= limit || a == b) return;
  if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) differ(v, b.contains(k) ? b[k] : nlohmann::json(), at + "." + k, out, limit);
    for (const auto& [k, v] : b.items())
      if (!a.contains(k)) differ(nlohmann::json(), v, at + "." + k, out, limit);
    return;
  }
  out.push_back(at.substr(1) + ": the store's " + (a.is_null() ? std::string("(none)") : shown(a)) + ", this run's " +
                (b.is_null() ? std::string("(none)") : shown(b)));
}

}  // namespace

nlohmann::json run_configuration(const nlohmann::json& run_doc) {
  const auto part = [&](const char* key) { return run_doc.contains(key) ? run_doc[key] : nlohmann::json(); };
  const nlohmann::json suite = part("suite");
  return {{"suite_sha256", suite.is_object() && suite.contains("sha256") ? suite["sha256"] : nlohmann::json()},
          {"metric_parameters", part("metric_parameters")},
          {"physics", part("physics")},
          {"methods", part("methods")}};
}

std::vector<std::string> configuration_differences(const nlohmann::json& store, const nlohmann::json& run,
                                                   size_t limit) {
  std::vector<std::string> out;
  differ(store, run, "", out, limit);
  return out;
}

StoreClaim::StoreClaim(StoreClaim&& other) noexcept : active_(other.active_) { other.active_ = -1; }

StoreClaim::~StoreClaim() {
  if (active_ >= 0) ::close(active_);
}

StoreClaim claim_store(const std::string& root, const nlohmann::json& run_doc, bool force) {
  const fs::path dir(root);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(root + ": cannot create the results store: " + ec.message());
  const CheckLock check(dir / ".lock");
  StoreClaim claim(open_lock(dir / ".active"));
  // Another run holds .active shared while it runs; only a store nobody writes can be had exclusively.
  const bool others_active = lock(claim.active_, LOCK_EX | LOCK_NB) != 0;
  const fs::path run_json = dir / "run.json";
  if (fs::exists(run_json, ec)) {
    nlohmann::json old;
    try {
      old = read_json_object(run_json.string(), "run.json");
    } catch (const std::invalid_argument&) {
      old = nlohmann::json::object();  // a run.json that cannot be read describes no configuration
    }
    const std::vector<std::string> diff = configuration_differences(run_configuration(old), run_configuration(run_doc));
    if (!diff.empty()) {
      std::string what;
      for (const std::string& d : diff) what += "\n  " + d;
      if (others_active)
        throw std::invalid_argument(run_json.string() +
                                    ": another run of a different configuration is writing this "
                                    "store now; use another --out. The configurations differ in:" +
                                    what);
      if (holds_items(dir) && !force)
        throw std::invalid_argument(run_json.string() +
                                    ": the store holds results of a different configuration, so "
                                    "this run would mix the two. Use another --out, or --force to remove them and "
                                    "start over. The configurations differ in:" +
                                    what);
      if (force) {
        fs::remove_all(dir / "items", ec);
        fs::remove_all(dir / "meshes", ec);
      }
    }
  }
  write_file_atomic(run_json.string(), json_text(run_doc) + "\n");
  if (lock(claim.active_, LOCK_SH) != 0)
    throw std::runtime_error((dir / ".active").string() + ": cannot lock the store: " + std::strerror(errno));
  return claim;
}

}  // namespace atlas
