// Google Benchmark: the refinement's per-iteration terms that dominate on large meshes, against
// the forward signed-volume centroid of the same mesh as the anchor in the same run:
//   BM_Centroid       signed_volume_centroid (one pass over the faces)   -- the anchor
//   BM_CentroidVjp    its vertex gradient (the analytic cofactor form L_stable uses)
//   BM_ChamferPairs   nearest-vertex pairs both ways (the Chamfer term, every 10 iterations)
//   BM_FidelityBudget the symmetric surface distance of the budget check (Embree closest points,
//                     4000 samples besides the vertices; every 20 iterations, when the bound
//                     below is over the budget)
//   BM_FidelityBound  the search-free upper bound the budget check tries first
//   BM_Normal, BM_Laplacian, BM_Stable  L_normal, L_laplacian and L_stable with their gradients
//                     (every iteration)
//   BM_Refine         the whole atlas3d method at its defaults (one run: issue 17's diplodocus target)
// Registered for every placed OBJ in $ATLAS_BENCH_MESHES as BM_<name>/<file stem>.
#include <benchmark/benchmark.h>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "methods/atlas3d/atlas3d_method.h"
#include "methods/atlas3d/l_fidelity.h"
#include "methods/atlas3d/l_normal.h"
#include "methods/atlas3d/l_stable.h"
#include "methods/atlas3d/mass_properties_vjp.h"
#include "metrics/surface_distance.h"

namespace atlas {
namespace {

/// The mesh moved a little, as an iterate of the refinement is.
Eigen::MatrixX3d iterate_of(const Mesh& m) { return m.V * 1.001; }

void BM_Centroid(benchmark::State& state, const Mesh* mesh) {
  for (auto _ : state) benchmark::DoNotOptimize(signed_volume_centroid(mesh->V, mesh->F, mesh->centroid_origin).x());
}

void BM_CentroidVjp(benchmark::State& state, const Mesh* mesh) {
  Eigen::MatrixX3d grad = Eigen::MatrixX3d::Zero(mesh->V.rows(), 3);
  for (auto _ : state) {
    signed_volume_centroid_vjp(mesh->V, mesh->F, Eigen::Vector3d(0.3, -0.2, 1.0), grad, mesh->centroid_origin);
    benchmark::DoNotOptimize(grad.data());
  }
}

void BM_ChamferPairs(benchmark::State& state, const Mesh* mesh) {
  const FidelityReference ref = fidelity_reference(mesh->V, mesh->F);
  const Eigen::MatrixX3d V = iterate_of(*mesh);
  for (auto _ : state) benchmark::DoNotOptimize(chamfer_pairs(V, ref).to_input.data());
}

/// The input prepared as the budget check prepares it (4000 samples a side), and a moved iterate.
struct BudgetCase {
  static SurfaceDistanceSettings settings() {
    SurfaceDistanceSettings s;
    s.samples = 4000;
    return s;
  }
  explicit BudgetCase(const Mesh& mesh) : ref(mesh, settings()), moved(mesh) { moved.V = iterate_of(mesh); }
  SurfaceReference ref;
  Mesh moved;
};

void BM_FidelityBudget(benchmark::State& state, const Mesh* mesh) {
  const BudgetCase b(*mesh);
  for (auto _ : state) benchmark::DoNotOptimize(b.ref.distance_to(b.moved).chamfer);
}

void BM_FidelityBound(benchmark::State& state, const Mesh* mesh) {
  const BudgetCase b(*mesh);
  const double exact = b.ref.distance_to(b.moved).chamfer, bound = b.ref.chamfer_bound(b.moved);
  for (auto _ : state) benchmark::DoNotOptimize(b.ref.chamfer_bound(b.moved));
  state.counters["bound_over_exact"] = bound / exact;
}

void BM_Normal(benchmark::State& state, const Mesh* mesh) {
  const FaceAdjacency adjacency = face_adjacency(mesh->F);
  const Eigen::MatrixX3d V = iterate_of(*mesh);
  for (auto _ : state) benchmark::DoNotOptimize(L_normal(V, adjacency).value);
}

void BM_Laplacian(benchmark::State& state, const Mesh* mesh) {
  const FidelityReference ref = fidelity_reference(mesh->V, mesh->F);
  const Eigen::MatrixX3d V = iterate_of(*mesh);
  for (auto _ : state) benchmark::DoNotOptimize(L_laplacian(V, ref).value);
}

void BM_Stable(benchmark::State& state, const Mesh* mesh) {
  const Eigen::MatrixX3d V = iterate_of(*mesh);
  for (auto _ : state) benchmark::DoNotOptimize(L_stable(V, mesh->F, StableSettings{}, mesh->centroid_origin).value);
}

void BM_Refine(benchmark::State& state, const Mesh* mesh) {
  const std::unique_ptr<Method> method = std::make_unique<Atlas3dMethod>();
  for (auto _ : state) {
    RefineLog log;
    benchmark::DoNotOptimize(method->refine(*mesh, MethodConfig{}, &log).V.data());
    state.counters["iterations"] = double(log.iterations.size());
    state.counters["attempts"] = double(log.attempts.size());
  }
}

}  // namespace

/// Registers the refinement-term benchmarks for `mesh` (kept alive by the caller).
void register_refine_term_benchmarks(const std::string& id, const Mesh* mesh) {
  benchmark::RegisterBenchmark(("BM_Centroid/" + id).c_str(), BM_Centroid, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_CentroidVjp/" + id).c_str(), BM_CentroidVjp, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_ChamferPairs/" + id).c_str(), BM_ChamferPairs, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_FidelityBudget/" + id).c_str(), BM_FidelityBudget, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_FidelityBound/" + id).c_str(), BM_FidelityBound, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_Normal/" + id).c_str(), BM_Normal, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_Laplacian/" + id).c_str(), BM_Laplacian, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_Stable/" + id).c_str(), BM_Stable, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_Refine/" + id).c_str(), BM_Refine, mesh)
      ->Unit(benchmark::kSecond)
      ->UseRealTime()
      ->Iterations(1);
}

}  // namespace atlas
