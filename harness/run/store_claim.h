// A run's claim on its results store, so that two runs cannot corrupt one store: runs of the same
// configuration share it (the shards of a Slurm array fill one store at once), and a run of another
// configuration is refused while the store holds results of the first. The check of run.json and its
// write are one step across processes: STORE/.lock is taken exclusively for that step, and every run
// holds STORE/.active shared for as long as it runs, so a run can tell whether another is writing
// the store now. Both are flock(2) locks, which the kernel releases when a process dies.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atlas {

/// The parts of run.json that decide every item's results: the suite file, the metric parameters,
/// the physics and the methods' resolved configs. (Shards, threads and the tool's build do not.)
nlohmann::json run_configuration(const nlohmann::json& run_doc);

/// Where two configurations differ, a line per differing value ("metric_parameters.perturbation.trials:
/// the store's 7, this run's 100"), at most `limit` lines.
std::vector<std::string> configuration_differences(const nlohmann::json& store, const nlohmann::json& run,
                                                   size_t limit = 6);

/// Held by a run while it writes a store; releases the store when it goes.
class StoreClaim {
 public:
  StoreClaim(StoreClaim&& other) noexcept;
  StoreClaim(const StoreClaim&) = delete;
  StoreClaim& operator=(const StoreClaim&) = delete;
  ~StoreClaim();

 private:
  friend StoreClaim claim_store(const std::string&, const nlohmann::json&, bool);
  explicit StoreClaim(int active) : active_(active) {}
  int active_ = -1;  // STORE/.active, held shared
};

/// Claims the store at `root` for a run whose run.json is `run_doc`, and writes run.json. When the
/// store's run.json has another configuration: refused (std::invalid_argument naming what differs)
/// while another run is writing the store, or while the store holds items, unless `force`, which
/// first removes the items and refined meshes of the other configuration. Throws std::runtime_error
/// naming the file when a lock cannot be taken.
StoreClaim claim_store(const std::string& root, const nlohmann::json& run_doc, bool force);

}  // namespace atlas
