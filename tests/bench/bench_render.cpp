// The renderer's speed on the 54k-vertex figure, 120 views at 512 x 512 (threestudio's test
// cameras), against BM_Trd of the same mesh in the same run:
//   BM_RenderBvh    the BVH build (Embree, built for rays)
//   BM_RenderTrace  tracing plus shading at 1 spp over the 120 views, run as `render` runs them
//                   (views two at a time on the pool, each split into tiles); rays cast by the
//                   renderer's own loop: counter Mrays_per_s; Mtraced_per_s counts only the rays
//                   inside the mesh's projected outline, given to Embree
//   BM_RenderViews  the whole `atlas-bench render` job at 1 spp, four passes, written to a
//                   temporary folder; counters split it into bvh_s, trace_s and encode_s (the
//                   latter two summed over views, which run two at a time)
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "engine/parallel/task_pool.h"
#include "engine/render/render_view.h"
#include "engine/render/render_views.h"

namespace atlas {
namespace {

Eigen::Vector3d bbox_centre(const Mesh& m) {
  return 0.5 * (m.V.colwise().minCoeff() + m.V.colwise().maxCoeff()).transpose();
}

void BM_RenderBvh(benchmark::State& state, const Mesh* mesh) {
  for (auto _ : state) {
    const RenderScene scene(*mesh, nullptr);
    benchmark::DoNotOptimize(&scene);
  }
}

void BM_RenderTrace(benchmark::State& state, const Mesh* mesh) {
  set_worker_threads(0);
  const RenderScene scene(*mesh, nullptr);
  const std::vector<Camera> cams = orbit_cameras(OrbitRig{}, bbox_centre(*mesh), 512, 512);
  ShadeSettings shade;
  shade.spp = 1;
  shade.depth = false;
  long long rays = 0, traced = 0;
  double covered = 0;
  std::vector<long long> view_rays(cams.size()), view_traced(cams.size());
  std::vector<double> view_covered(cams.size());
  for (auto _ : state) {
    // As `render` runs them: views two at a time on the pool, each split into tiles.
    parallel_for(cams.size(), [&](size_t k) {
      const Frame f = render_view(scene, cams[k], shade);
      view_rays[k] = f.rays;
      view_traced[k] = f.traced;
      double m = 0;
      for (float v : f.mask) m += v;
      view_covered[k] = m;
    });
    for (size_t k = 0; k < cams.size(); ++k) rays += view_rays[k], traced += view_traced[k], covered += view_covered[k];
  }
  state.counters["coverage"] = covered / double(rays);  // the share of rays that hit the figure
  state.counters["Mrays_per_s"] = benchmark::Counter(1e-6 * double(rays), benchmark::Counter::kIsRate);
  state.counters["Mtraced_per_s"] = benchmark::Counter(1e-6 * double(traced), benchmark::Counter::kIsRate);
  state.counters["traced_share"] = double(traced) / double(rays);
  state.counters["threads"] = worker_threads();
}

void BM_RenderViews(benchmark::State& state, const Mesh* mesh) {
  set_worker_threads(0);
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("atlas-bench-render-" + std::to_string(::getpid()))).string();
  ViewSettings s;
  s.shade.spp = 1;
  RenderedViews last;
  for (auto _ : state) last = render_views(*mesh, s, dir);
  std::filesystem::remove_all(dir);
  state.counters["bvh_s"] = last.bvh_seconds;
  state.counters["trace_s"] = last.trace_seconds;
  state.counters["encode_s"] = last.encode_seconds;
  state.counters["files"] = double(last.files.size());
}

}  // namespace

/// Registers the renderer benchmarks for `mesh` (z up; kept alive by the caller).
void register_render_benchmarks(const std::string& id, const Mesh* mesh) {
  benchmark::RegisterBenchmark(("BM_RenderBvh/" + id).c_str(), BM_RenderBvh, mesh)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark(("BM_RenderTrace/" + id).c_str(), BM_RenderTrace, mesh)
      ->Unit(benchmark::kSecond)
      ->UseRealTime()
      ->Iterations(1);
  benchmark::RegisterBenchmark(("BM_RenderViews/" + id).c_str(), BM_RenderViews, mesh)
      ->Unit(benchmark::kSecond)
      ->UseRealTime()
      ->Iterations(1);
}

}  // namespace atlas
