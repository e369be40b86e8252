// Google Benchmark: L_stand as a training loop pays for it, against the bare 2 s simulation of an
// already built model of the same mesh (BM_StandSimulate, the anchor: hull-band candidates).
//   BM_StandValue     one forward evaluation of the loss on an iterate (L_stand_value): mass
//                     properties, the model (every vertex a candidate, the clustering kept from the
//                     last call and refit), 2 s simulated, value only
//   BM_StandGradient  one L_stand with its gradient on an iterate (forward run recorded, reverse
//                     pass, centre-of-mass chain), the clustering kept from the last call
//   BM_Stand{Value,Gradient}Cold  the same for a single call with nothing kept (new clustering)
// The iterates alternate between the mesh and a copy moved by 0.1 %, as a refinement's iterates
// move, so every call weighs and refits moved vertices. Registered for every placed OBJ in
// $ATLAS_BENCH_MESHES as BM_Stand<name>/<file stem>.
#include <array>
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

/// The mesh and a copy moved by 0.1 %: the iterates a benchmark alternates between.
std::array<Mesh, 2> iterates(const Mesh& mesh) {
  Mesh moved = mesh;
  moved.V *= 1.001;
  return {mesh, moved};
}

void BM_StandValue(benchmark::State& state, const Mesh* mesh, bool keep_layout) {
  const StandSettings st;
  const std::array<Mesh, 2> it = iterates(*mesh);
  CandidateLayout layout;
  double value = 0;
  size_t k = 0;
  for (auto _ : state) {
    if (!keep_layout) layout = CandidateLayout{};
    value = L_stand_value(it[k++ % 2], st, &layout);
    benchmark::DoNotOptimize(value);
  }
  state.counters["L_stand"] = value;
}

void BM_StandSimulate(benchmark::State& state, const Mesh* mesh) {
  const StandSettings st;
  const SimModel<double> m = build_sim_model(*mesh, mass_properties(*mesh, st.profile.mass, st.profile.density),
                                             st.profile, st.platform, ContactSet::kAuto, default_hull_band(*mesh));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(m, rest_state(m), SimSettings{}).states.back().q.w());
}

void BM_StandGradient(benchmark::State& state, const Mesh* mesh, bool keep_layout) {
  const StandSettings st;
  const std::array<Mesh, 2> it = iterates(*mesh);
  CandidateLayout layout;
  double value = 0;
  size_t k = 0;
  for (auto _ : state) {
    if (!keep_layout) layout = CandidateLayout{};
    const LossValue lv = L_stand(it[k++ % 2], st, &layout);
    value = lv.value;
    benchmark::DoNotOptimize(lv.gradient.data());
  }
  state.counters["L_stand"] = value;
  state.counters["vertices"] = static_cast<double>(mesh->V.rows());
}

}  // namespace

/// Registers the L_stand benchmarks for `mesh` (kept alive by the caller).
void register_stand_benchmarks(const std::string& id, const Mesh* mesh) {
  benchmark::RegisterBenchmark(("BM_StandSimulate/" + id).c_str(), BM_StandSimulate, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  for (const bool keep : {true, false}) {
    const std::string cold = keep ? "" : "Cold";
    benchmark::RegisterBenchmark(("BM_StandValue" + cold + "/" + id).c_str(), BM_StandValue, mesh, keep)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_StandGradient" + cold + "/" + id).c_str(), BM_StandGradient, mesh, keep)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace atlas
