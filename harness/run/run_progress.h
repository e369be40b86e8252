// What a run says as it goes and when it ends: the progress lines of `atlas-bench run` (and of
// atlas_bench.run in Python), and its closing summary.
#pragma once

#include <chrono>
#include <string>

#include "harness/run/benchmark_run.h"
#include "harness/run/suite.h"

namespace atlas {

/// "12 s", "3m05s" or "2h10m".
std::string duration_text(double seconds);

/// Progress on stderr: one line rewritten in place on a terminal, a plain line per finished row
/// otherwise, with the rows cached and failed so far and an estimate of the time left.
class RunProgress {
 public:
  /// `quiet`: print nothing.
  explicit RunProgress(bool quiet);

  /// Prints what `event` changes.
  void operator()(const RowEvent& event);

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_;
  size_t computed_ = 0, cached_ = 0, failed_ = 0;
  std::string current_;
};

/// The run's closing lines: rows computed, cached and failed, the time, threads, the store, and
/// the time by stage.
std::string summary_text(const Suite& suite, const RunOptions& options, const RunSummary& summary,
                         const std::string& store_dir);

}  // namespace atlas
