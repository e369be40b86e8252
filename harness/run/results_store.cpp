#include "harness/run/results_store.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

// Whether process `pid` of this host still runs.
bool alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

ResultsStore::ResultsStore(std::string root) : root_(std::move(root)) {}

std::string ResultsStore::item_name(const std::string& source, const std::string& method, const std::string& id) {
  return "items/" + source + "/" + method + "/" + id + ".json";
}

std::string ResultsStore::mesh_name(const std::string& source, const std::string& method, const std::string& id,
                                    const std::string& suffix) {
  return "meshes/" + source + "/" + method + "/" + id + suffix;
}

std::string ResultsStore::path_of(const std::string& name) const { return (fs::path(root_) / name).string(); }

std::optional<nlohmann::json> ResultsStore::read(const std::string& name) const {
  std::ifstream in(path_of(name), std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  nlohmann::json doc = nlohmann::json::parse(bytes.str(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) return std::nullopt;
  return doc;
}

void ResultsStore::write(const std::string& name, const nlohmann::json& doc) const {
  write_file_atomic(path_of(name), json_text(doc) + "\n");
}

int ResultsStore::remove_stale_temporaries() const {
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return 0;
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  const std::string ours = std::string(".tmp.") + host + ".";
  int removed = 0;
  for (auto it = fs::recursive_directory_iterator(root_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string name = it->path().filename().string();
    const size_t at = name.find(ours);
    if (at == std::string::npos) continue;
    // <file>.tmp.<host>.<pid>.<counter>
    const std::string rest = name.substr(at + ours.size());
    const long pid = std::atol(rest.substr(0, rest.find('.')).c_str());
    if (alive(pid)) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace atlas
