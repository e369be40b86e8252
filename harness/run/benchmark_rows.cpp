#include "harness/run/benchmark_rows.h"

#include <stdexcept>

namespace atlas {

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  const std::string what = "--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/4";
  if (slash == std::string::npos) throw std::invalid_argument(what);
  Shard s;
  try {
    size_t used_k = 0, used_n = 0;
    s.k = std::stoi(text.substr(0, slash), &used_k);
    s.n = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument(what);
  } catch (const std::logic_error&) {
    throw std::invalid_argument(what);
  }
  if (s.n < 1 || s.k < 1 || s.k > s.n) throw std::invalid_argument(what);
  return s;
}

std::vector<BenchmarkRow> benchmark_rows(const Suite& suite, const std::vector<std::string>& methods) {
  std::vector<BenchmarkRow> rows;
  for (const SuiteEntry& e : suite.entries) {
    if (!e.error.empty()) {
      for (const std::string& m : methods) rows.push_back({rows.size(), &e, nullptr, "given", m});
      continue;
    }
    for (const SuiteSource& s : e.sources)
      for (const std::string& m : methods) rows.push_back({rows.size(), &e, &s, s.label, m});
  }
  return rows;
}

std::vector<BenchmarkRow> shard_rows(const std::vector<BenchmarkRow>& rows, const Shard& shard) {
  std::vector<BenchmarkRow> out;
  for (const BenchmarkRow& r : rows)
    if (static_cast<int>(r.index % static_cast<size_t>(shard.n)) == shard.k - 1) out.push_back(r);
  return out;
}

}  // namespace atlas
