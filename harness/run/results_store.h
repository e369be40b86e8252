// The results store of a benchmark run (results/RUN/): run.json, one record per row under
// items/<source>/<method>/<id>.json, refined meshes and their logs under meshes/. Every file is
// written whole (temporary name, then rename), so N processes may fill one store at once.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace atlas {

/// A results store rooted at a folder.
class ResultsStore {
 public:
  /// The store at `root` (created on first write).
  explicit ResultsStore(std::string root);

  /// The store's folder.
  const std::string& root() const { return root_; }

  /// items/<source>/<method>/<id>.json, relative to the root.
  static std::string item_name(const std::string& source, const std::string& method, const std::string& id);
  /// meshes/<source>/<method>/<id><suffix>, relative to the root.
  static std::string mesh_name(const std::string& source, const std::string& method, const std::string& id,
                               const std::string& suffix);

  /// The full path of a name relative to the root.
  std::string path_of(const std::string& name) const;

  /// The record at `name`, or nothing when it is missing or not a whole JSON object.
  std::optional<nlohmann::json> read(const std::string& name) const;

  /// Writes `doc` (2-space indented, newline-terminated) at `name`, atomically.
  void write(const std::string& name, const nlohmann::json& doc) const;

  /// Removes temporary files left by processes of this host that no longer run (a killed run);
  /// those of running processes and of other hosts are left alone. Returns how many it removed.
  int remove_stale_temporaries() const;

 private:
  std::string root_;
};

}  // namespace atlas
