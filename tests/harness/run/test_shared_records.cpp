// Metrics computed once per judged mesh in a run (run/shared_records): rows that judge the same
// mesh share one computation and get the same part; another mesh is computed anew; a failure
// reaches every row that shares it.
#include <atomic>
#include <stdexcept>

#include <gtest/gtest.h>

#include "engine/parallel/task_pool.h"
#include "harness/run/shared_records.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// Counts its evaluations; its value is the mesh's vertex count, so a wrong copy shows.
class CountingMetric : public Metric {
 public:
  explicit CountingMetric(std::atomic<int>* calls, bool fail = false) : calls_(calls), fail_(fail) {}
  std::string name() const override { return "counting"; }
  nlohmann::json parameters() const override { return nlohmann::json::object(); }
  std::vector<std::string> keys() const override { return {"vertex_count"}; }
  nlohmann::json evaluate(const MetricInput& in) const override {
    ++*calls_;
    if (fail_) throw std::runtime_error("counting failed on " + in.id);
    return {{"vertex_count", in.upright.V.rows()}};
  }

 private:
  std::atomic<int>* calls_;
  bool fail_;
};

TEST(SharedRecords, TheSameMeshIsMeasuredOnceAndSharedByEveryRow) {
  std::atomic<int> calls{0};
  MetricList metrics;
  metrics.push_back(std::make_unique<CountingMetric>(&calls));
  const Mesh box = test::box(1, 1, 1);
  Mesh taller = box;
  taller.V.col(2) *= 2;
  SharedRecords shared;
  std::vector<nlohmann::json> records(6);
  set_worker_threads(2);
  parallel_for(records.size(), [&](size_t i) {
    std::map<std::string, double> seconds;
    shared.fill(i < 4 ? "box" : "tall", i < 4 ? box : taller, Physics{}, metrics, records[i], &seconds);
  });
  set_worker_threads(0);
  EXPECT_EQ(calls.load(), 2);
  for (size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i]["vertex_count"], box.V.rows());
    EXPECT_EQ(records[i]["mass"], records[i < 4 ? 0 : 4]["mass"]) << "rows of one mesh carry one body";
  }
  EXPECT_DOUBLE_EQ(records[4]["mass"].get<double>(), 2 * records[0]["mass"].get<double>());  // measured as itself
  // The same vertices under another id are another item (draws are keyed by the id).
  nlohmann::json other;
  shared.fill("box-copy", box, Physics{}, metrics, other, nullptr);
  EXPECT_EQ(calls.load(), 3);
}

TEST(SharedRecords, AFailureReachesEveryRowThatSharesIt) {
  std::atomic<int> calls{0};
  MetricList metrics;
  metrics.push_back(std::make_unique<CountingMetric>(&calls, true));
  const Mesh box = test::box(1, 1, 1);
  SharedRecords shared;
  nlohmann::json a, b;
  EXPECT_THROW(shared.fill("box", box, Physics{}, metrics, a, nullptr), std::runtime_error);
  try {
    shared.fill("box", box, Physics{}, metrics, b, nullptr);
    FAIL() << "the second row did not see the failure";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "counting failed on box");
  }
  EXPECT_EQ(calls.load(), 1);
}

}  // namespace
}  // namespace atlas
