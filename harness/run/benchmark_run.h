// `atlas-bench run`: every row of a suite (prompt x source x method) through its method and the
// run's metrics into a results store, resuming from what the store already holds.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/run/benchmark_rows.h"
#include "harness/run/record.h"
#include "harness/run/suite.h"
#include "methods/method.h"

namespace atlas {

/// Everything that decides a run's results besides the suite.
struct RunOptions {
  std::vector<std::string> methods = {"baseline", "atlas3d"};
  std::map<std::string, MethodConfig> configs;  ///< per method; absent: its defaults
  std::vector<std::string> metrics = {"static", "trd", "dso", "perturbation"};
  nlohmann::json metric_params = nlohmann::json::object();  ///< {metric: {parameter: value}}
  std::string params_source = "(defaults)";                 ///< where metric_params came from
  Physics physics;
  Shard shard;
  bool force = false;  ///< recompute items whose key is unchanged
};

/// What happened to one row, reported as the run goes.
struct RowEvent {
  const BenchmarkRow* row = nullptr;
  enum class Kind { kStarted, kComputed, kCached, kFailed } kind = Kind::kStarted;
  size_t finished = 0;  ///< rows of this process finished so far (computed, cached or failed)
  size_t total = 0;     ///< rows this process takes
  double seconds = 0;   ///< the row's own time (computed or failed rows)
  std::string error;    ///< the record's error (failed rows)
};

/// The run's totals, and where its time went.
struct RunSummary {
  size_t rows = 0;   ///< rows of the whole run (every shard)
  size_t taken = 0;  ///< rows this process took
  size_t computed = 0, cached = 0, failed = 0;
  int stale_temporaries_removed = 0;
  double seconds = 0;
  std::map<std::string, double> stage_seconds;  ///< summed over computed rows: load, refine, each metric
};

/// Runs `suite` under `options` into the store at `store_dir`: writes run.json (and tally.csv, a
/// copy of the suite's "tally" file, or removes an earlier one when the suite names none), then each row of
/// the shard whose record is missing, failed, or keyed differently (or all with `force`), rows in
/// parallel on the process's task pool. Methods, configs and metric parameters are checked first
/// and throw std::invalid_argument naming the bad value; a bad mesh becomes an error record and the
/// run goes on. `on_row` (may be empty) is called under a lock as rows start and finish.
RunSummary run_benchmark(const Suite& suite, const std::string& store_dir, const RunOptions& options,
                         const std::function<void(const RowEvent&)>& on_row);

}  // namespace atlas
