// A row's record computed once per distinct judged mesh: a refinement that returns its
// input unchanged (it already stood) is judged on the very mesh of the baseline row, so the two
// rows share one computation and carry the same numbers.
#pragma once

#include <future>
#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "harness/run/record.h"

namespace atlas {

/// fill_record's part of a record, memoised on the judged mesh's content (id, vertices, faces).
class SharedRecords {
 public:
  /// Fills `record` as fill_record does. The first row with this mesh computes (its metric times
  /// go to *seconds); a later one copies the result, waiting while it is in progress, and adds its
  /// wait to (*seconds)["shared_wait"]. A failure is rethrown to every row that shares it.
  void fill(const std::string& id, const Mesh& upright, const Physics& physics, const MetricList& metrics,
            nlohmann::json& record, std::map<std::string, double>* seconds, const std::string& files_root = "",
            const std::string& prompt = "");

 private:
  std::mutex lock_;
  std::map<std::string, std::shared_future<nlohmann::json>> done_;
};

}  // namespace atlas
