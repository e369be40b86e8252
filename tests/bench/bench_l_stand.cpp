// Google Benchmark: one L_stand gradient (forward run recorded, reverse pass, COM chain) against
// one forward evaluation of the same loss (model built from the mesh, 2 s simulated, value only),
// and against the bare 2 s simulation of an already built model. Registered for every placed OBJ
// in $ATLAS_BENCH_MESHES as BM_Stand{Value,Gradient,Simulate}/<file stem>.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/mesh/load_mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/placed_body.h"
#include "methods/atlas3d/l_stand.h"

namespace atlas {
namespace {

void BM_StandValue(benchmark::State& state, const Mesh* mesh) {
  const StandSettings st;
  for (auto _ : state) {
    const SimModel<double> m = build_sim_model(*mesh, mass_properties(*mesh, st.profile.mass, st.profile.density),
                                               st.profile, st.platform, ContactSet::kAuto, default_hull_band(*mesh));
    SimSettings sim;
    sim.T = st.T;
    const Trajectory t = simulate(m, rest_state(m), sim);
    benchmark::DoNotOptimize((t.states.back().q.toRotationMatrix() - Eigen::Matrix3d::Identity()).squaredNorm());
  }
}

void BM_StandSimulate(benchmark::State& state, const Mesh* mesh) {
  const StandSettings st;
  const SimModel<double> m = build_sim_model(*mesh, mass_properties(*mesh, st.profile.mass, st.profile.density),
                                             st.profile, st.platform, ContactSet::kAuto, default_hull_band(*mesh));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(m, rest_state(m), SimSettings{}).states.back().q.w());
}

void BM_StandGradient(benchmark::State& state, const Mesh* mesh) {
  const StandSettings st;
  double value = 0;
  for (auto _ : state) {
    const LossValue lv = L_stand(*mesh, st);
    value = lv.value;
    benchmark::DoNotOptimize(lv.gradient.data());
  }
  state.counters["L_stand"] = value;
  state.counters["vertices"] = static_cast<double>(mesh->V.rows());
}

}  // namespace

/// Registers the three L_stand benchmarks for `mesh` (kept alive by the caller).
void register_stand_benchmarks(const std::string& id, const Mesh* mesh) {
  benchmark::RegisterBenchmark(("BM_StandSimulate/" + id).c_str(), BM_StandSimulate, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_StandValue/" + id).c_str(), BM_StandValue, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_StandGradient/" + id).c_str(), BM_StandGradient, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace atlas
