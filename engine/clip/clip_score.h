// The CLIP score of a prompt over views (paper appendix): 100 * cos(image embedding, text
// embedding) per view, and the mean over views.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/clip/clip_model.h"
#include "engine/image/image.h"

namespace atlas {

/// Scores of one prompt over its views.
struct ClipScores {
  std::vector<double> per_view;  ///< in the order of the views
  double mean = 0;               ///< over the views
};

/// 100 * cos(a, b), in double; 0 when either vector is zero.
double clip_cosine_score(const std::vector<float>& a, const std::vector<float>& b);

/// Scores `tokens` (77 ids) against `views`: each view preprocessed for model.image_size()
/// (clip_preprocess, split over the task pool; the same pixels for any thread count) and embedded
/// in batches of `batch` views. Throws std::invalid_argument for no view or batch < 1.
ClipScores clip_scores(const ClipModel& model, const std::vector<int64_t>& tokens, const std::vector<Image8>& views,
                       int batch = 8);

}  // namespace atlas
