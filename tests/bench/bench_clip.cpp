// The CLIP harness's own cost per view, on one core, beside the model's own time:
//   BM_ClipPreprocess/S  (time per view) a 512 x 512 render to CLIP's S x S input (Pillow-exact bicubic, crop,
//                        normalisation, CHW packing), S = 224 and 336
//   BM_ClipCosine        one 768-dimensional score (CLIP ViT-L/14's embedding size)
//   BM_ClipTokenize      one prompt to its 77 ids
//   BM_ClipModel         the model's image branch on 8 preprocessed views, when
//                        $ATLAS_CLIP_BENCH_MODEL names a combined export (scripts/benchmark.sh
//                        writes a small test model; its time is not CLIP-L's)
#include <cstdlib>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "engine/clip/clip_model.h"
#include "engine/clip/clip_preprocess.h"
#include "engine/clip/clip_score.h"
#include "engine/clip/clip_tokenizer.h"
#include "engine/parallel/task_pool.h"

namespace atlas {
namespace {

Image8 test_view(int side) {
  Image8 im{side, side, std::vector<uint8_t>(size_t(side) * side * 3)};
  for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = uint8_t((i * 2654435761u) >> 24);
  return im;
}

void BM_ClipPreprocess(benchmark::State& state) {
  const int side = int(state.range(0));
  const Image8 view = test_view(512);
  std::vector<float> out(size_t(3) * side * side);
  for (auto _ : state) {
    clip_preprocess(view, side, out.data());
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ClipPreprocess)->Arg(224)->Arg(336)->Unit(benchmark::kMillisecond);

void BM_ClipCosine(benchmark::State& state) {
  std::vector<float> a(768), b(768);
  for (size_t i = 0; i < a.size(); ++i) a[i] = float(i % 7) - 3.f, b[i] = float(i % 5) - 2.f;
  for (auto _ : state) benchmark::DoNotOptimize(clip_cosine_score(a, b));
}
BENCHMARK(BM_ClipCosine);

void BM_ClipTokenize(benchmark::State& state) {
  if (!std::filesystem::exists(default_clip_vocabulary_path())) {
    state.SkipWithError("no CLIP vocabulary (run scripts/setup.sh)");
    return;
  }
  const ClipTokenizer t;
  for (auto _ : state)
    benchmark::DoNotOptimize(t.tokenize("a bronze statue of a knight resting both hands on a sword"));
}
BENCHMARK(BM_ClipTokenize)->Unit(benchmark::kMicrosecond);

void BM_ClipModel(benchmark::State& state) {
  const char* path = std::getenv("ATLAS_CLIP_BENCH_MODEL");
  if (path == nullptr || !clip_runtime_built()) {
    state.SkipWithError("set ATLAS_CLIP_BENCH_MODEL to a combined CLIP export (scripts/benchmark.sh does)");
    return;
  }
  const ClipModel model({path, "", ""}, {1});
  const int side = model.image_size(), n = 8;
  const size_t plane = size_t(3) * side * side;
  std::vector<float> pixels(plane * n);
  const Image8 view = test_view(512);
  for (int i = 0; i < n; ++i) clip_preprocess(view, side, pixels.data() + plane * size_t(i));
  for (auto _ : state) benchmark::DoNotOptimize(model.embed_images(pixels.data(), n));
  state.SetItemsProcessed(int64_t(state.iterations()) * n);  // items: views
}
BENCHMARK(BM_ClipModel)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace atlas
