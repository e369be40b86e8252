// Google Benchmark: the record of one mesh as `evaluate` makes it (static and TRD, no DSO), from a
// mesh already in memory: the C++ call atlas_bench.evaluate makes, the anchor of the Python
// package's overhead (tests/bench/python_overhead.py). Registered as BM_EvaluateRecord/<file stem>.
#include <string>

#include <benchmark/benchmark.h>

#include "harness/run/evaluate_mesh.h"

namespace atlas {
namespace {

void BM_EvaluateRecord(benchmark::State& state, const Mesh* mesh, const std::string& id) {
  EvaluateOptions o;
  o.dso = false;
  MeshItem item;
  item.id = id;
  item.path = mesh->source;
  double trd = 0;
  for (auto _ : state) {
    const nlohmann::json r = evaluate_loaded(item, *mesh, o);
    trd = r["trd"].get<double>();
  }
  state.counters["trd"] = trd;
}

}  // namespace

/// Registers BM_EvaluateRecord for `mesh` (kept alive by the caller).
void register_evaluate_benchmark(const std::string& id, const Mesh* mesh) {
  benchmark::RegisterBenchmark(("BM_EvaluateRecord/" + id).c_str(), BM_EvaluateRecord, mesh, id)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace atlas
