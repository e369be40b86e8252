// The rows of a benchmark: (prompt id, source, method), and the deterministic part of them a shard
// takes.
#pragma once

#include <string>
#include <vector>

#include "harness/run/suite.h"

namespace atlas {

/// One row: the method applied to one source mesh of one entry.
struct BenchmarkRow {
  size_t index = 0;  ///< position among all rows of the run
  const SuiteEntry* entry = nullptr;
  const SuiteSource* source = nullptr;  ///< null when the entry itself is unusable
  std::string source_label;             ///< the source's label ("given" for an unusable entry)
  std::string method;
};

/// Which part of the rows a process takes: rows whose index is k - 1 modulo n (k in 1..n).
struct Shard {
  int k = 1;
  int n = 1;
};

/// Parses "K/N" (1 <= K <= N). Throws std::invalid_argument saying what is wrong.
Shard parse_shard(const std::string& text);

/// Every row of `suite` under `methods`: entries in file order, each entry's sources by label,
/// methods in the order given. `suite` must outlive the rows.
std::vector<BenchmarkRow> benchmark_rows(const Suite& suite, const std::vector<std::string>& methods);

/// The rows `shard` takes, in order.
std::vector<BenchmarkRow> shard_rows(const std::vector<BenchmarkRow>& rows, const Shard& shard);

}  // namespace atlas
