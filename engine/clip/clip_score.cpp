#include "engine/clip/clip_score.h"

#include <cmath>
#include <stdexcept>

#include "engine/clip/clip_preprocess.h"
#include "engine/parallel/task_pool.h"

namespace atlas {

double clip_cosine_score(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("CLIP: image and text embeddings differ in length");
  double dot = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i)
    dot += double(a[i]) * b[i], aa += double(a[i]) * a[i], bb += double(b[i]) * b[i];
  if (aa == 0 || bb == 0) return 0;
  return 100.0 * dot / std::sqrt(aa * bb);
}

ClipScores clip_scores(const ClipModel& model, const std::vector<int64_t>& tokens, const std::vector<Image8>& views,
                       int batch) {
  if (views.empty()) throw std::invalid_argument("CLIP: no view to score");
  if (batch < 1) throw std::invalid_argument("CLIP: the batch must hold at least one view");
  const std::vector<float> text = model.embed_text(tokens);
  const int side = model.image_size();
  const size_t plane = size_t(3) * side * side;
  ClipScores out;
  std::vector<float> pixels;
  for (size_t first = 0; first < views.size(); first += size_t(batch)) {
    const size_t n = std::min(views.size() - first, size_t(batch));
    pixels.assign(plane * n, 0.f);
    parallel_for(n, [&](size_t i) { clip_preprocess(views[first + i], side, pixels.data() + plane * i); });
    for (const auto& image : model.embed_images(pixels.data(), int(n)))
      out.per_view.push_back(clip_cosine_score(image, text));
  }
  double sum = 0;
  for (double s : out.per_view) sum += s;
  out.mean = sum / double(out.per_view.size());
  return out;
}

}  // namespace atlas
