// Google Benchmark: simulation steps per second and TRD wall time per mesh, all-vertex vs hull
// contacts, and the full perturbation sweep (13 phi_max x 100 trials) on 1 and 2 threads.
// Meshes: a built-in 54k-vertex figure-like solid plus every placed OBJ named in
// $ATLAS_BENCH_MESHES (comma-separated), registered as BM_Trd/<contacts>/<file stem>; the sweep
// runs on the named OBJs only (BM_PerturbationSweep/<file stem>/threads:<n>).
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <benchmark/benchmark.h>

#include "engine/mesh/load_mesh.h"
#include "engine/mesh/place_upright.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/step.h"
#include "metrics/perturbation_success.h"
#include "metrics/trd.h"
#include "tests/support/shapes.h"

namespace atlas {
void register_stand_benchmarks(const std::string& id, const Mesh* mesh);        // bench_l_stand.cpp
void register_refine_term_benchmarks(const std::string& id, const Mesh* mesh);  // bench_refine_terms.cpp
void register_render_benchmarks(const std::string& id, const Mesh* mesh);       // bench_render.cpp
void register_evaluate_benchmark(const std::string& id, const Mesh* mesh);      // bench_evaluate.cpp
namespace {

// A 53,772-vertex figure-like solid: a bumpy body (40,962 vertices), a head and four feet
// (2,562 each), as overlapping shells the way generated meshes often come. It stands on its feet.
Mesh figure_54k() {
  Mesh m = test::sphere(0.5, 6);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    m.V.row(i) *= 1.0 + 0.04 * std::sin(9 * m.V(i, 0)) * std::cos(7 * m.V(i, 1));
  Mesh head = test::sphere(0.18, 4);
  head.V.col(2).array() += 0.6;
  m = test::merge(m, head, false);
  for (const auto& [x, y] :
       {std::pair{0.25, 0.25}, std::pair{-0.25, 0.25}, std::pair{0.25, -0.25}, std::pair{-0.25, -0.25}}) {
    Mesh foot = test::sphere(0.12, 4);
    foot.V.rowwise() += Eigen::RowVector3d(x, y, -0.5);
    m = test::merge(m, foot, false);
  }
  m.source = "figure-54k";
  place_upright(m, exact_mass_properties(m.V, m.F, 1000).com);
  return m;
}

SimModel<double> model(const Mesh& m, ContactSet c) {
  const PhysicsProfile p = physics_profile("atlas3d");
  return build_sim_model(m, mass_properties(m, p.mass, p.density), p, ground_plane(), c, default_hull_band(m));
}

void BM_Trd(benchmark::State& state, const Mesh* mesh, ContactSet contacts) {
  const SimModel<double> m = model(*mesh, contacts);
  double value = 0;
  for (auto _ : state) {
    value = trd(simulate(m, rest_state(m), SimSettings{}));
    benchmark::DoNotOptimize(value);
  }
  state.counters["vertices"] = static_cast<double>(mesh->V.rows());
  state.counters["candidates"] = static_cast<double>(m.contact_points.cols());
  state.counters["trd"] = value;
  state.counters["steps_per_s"] =
      benchmark::Counter(2000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_BuildModel(benchmark::State& state, const Mesh* mesh, ContactSet contacts) {
  for (auto _ : state) benchmark::DoNotOptimize(model(*mesh, contacts).contact_points.data());
}

// One iteration is the paper's whole sweep; the success rates are checked equal across thread counts
// by the tests, here only the wall time matters.
void BM_PerturbationSweep(benchmark::State& state, const Mesh* mesh, const std::string& id) {
  const PhysicsProfile p = physics_profile("atlas3d");
  const PlacedBody body(*mesh, mass_properties(*mesh, p.mass, p.density), p, ground_plane());
  PerturbationSettings st;
  set_worker_threads(static_cast<int>(state.range(0)));
  double mean_rate = 0;
  for (auto _ : state) {
    const PerturbationResult r = perturbation_sweep(body, id, st);
    mean_rate = 0;
    for (double x : r.success_rate) mean_rate += x / static_cast<double>(r.success_rate.size());
    benchmark::DoNotOptimize(mean_rate);
  }
  state.counters["vertices"] = static_cast<double>(mesh->V.rows());
  state.counters["mean_success"] = mean_rate;
  state.counters["trials_per_s"] = benchmark::Counter(
      static_cast<double>(st.phi_max.size() * static_cast<size_t>(st.trials)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}

std::vector<std::unique_ptr<Mesh>>& meshes() {
  static std::vector<std::unique_ptr<Mesh>> store;
  return store;
}

void register_mesh(const std::string& name, Mesh mesh) {
  meshes().push_back(std::make_unique<Mesh>(std::move(mesh)));
  const Mesh* m = meshes().back().get();
  for (const auto& [label, c] : {std::pair{"all", ContactSet::kAll}, std::pair{"hull", ContactSet::kHull}}) {
    benchmark::RegisterBenchmark(("BM_Trd/" + std::string(label) + "/" + name).c_str(), BM_Trd, m, c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_BuildModel/" + std::string(label) + "/" + name).c_str(), BM_BuildModel, m, c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace
}  // namespace atlas

int main(int argc, char** argv) {
  atlas::register_mesh("figure-54k", atlas::figure_54k());
  atlas::register_render_benchmarks("figure-54k", atlas::meshes().back().get());
  if (const char* list = std::getenv("ATLAS_BENCH_MESHES"); list != nullptr) {
    std::stringstream ss(list);
    for (std::string path; std::getline(ss, path, ',');) {
      if (path.empty()) continue;
      atlas::Mesh m = atlas::load_mesh(path);  // placed OBJs, as `atlas-bench place` writes them
      const std::string id = std::filesystem::path(path).stem().string();
      atlas::register_mesh(id, std::move(m));
      atlas::register_stand_benchmarks(id, atlas::meshes().back().get());
      atlas::register_refine_term_benchmarks(id, atlas::meshes().back().get());
      atlas::register_evaluate_benchmark(id, atlas::meshes().back().get());
      benchmark::RegisterBenchmark(("BM_PerturbationSweep/" + id).c_str(), atlas::BM_PerturbationSweep,
                                   atlas::meshes().back().get(), id)
          ->Arg(1)
          ->Arg(2)
          ->ArgName("threads")
          ->Iterations(1)
          ->Unit(benchmark::kSecond)
          ->UseRealTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
