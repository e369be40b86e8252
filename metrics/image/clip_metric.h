// The CLIP score in the run (paper Table 1): the judged mesh rendered from its own 120 test views
// (docs/protocol.md §4) and scored against the row's prompt with the user's CLIP export.
#pragma once

#include <memory>
#include <mutex>

#include "engine/clip/clip_model.h"
#include "engine/clip/clip_tokenizer.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/render_view.h"
#include "metrics/metric.h"

namespace atlas {

/// What the clip metric renders and which model scores it.
struct ClipSettings {
  ClipModelFiles files;    ///< none: the metric reports "not configured"
  std::string vocabulary;  ///< empty: default_clip_vocabulary_path()
  int threads = 1;         ///< ONNX Runtime intra-op threads
  int batch = 8;           ///< views per model call
  OrbitRig rig;            ///< 120 views at 15 degrees, 2.0 m, fovy 70 (threestudio's test cameras)
  int size = 512;          ///< rendered views are size x size, then preprocessed to the model's S
  ShadeSettings shade;     ///< 4 spp over a white background
};

/// clip_score (mean over views), clip_scores (per view), clip_status ("scored", "not configured",
/// "not built", "no prompt"), clip_model (layout and files). The model and vocabulary are loaded
/// once per process, on the first mesh.
class ClipMetric : public Metric {
 public:
  explicit ClipMetric(const ClipSettings& s);
  std::string name() const override { return "clip"; }
  /// The settings, with each model file's SHA-256 (a changed model is a changed result).
  nlohmann::json parameters() const override { return parameters_; }
  std::vector<std::string> keys() const override;
  nlohmann::json evaluate(const MetricInput& in) const override;

  /// True when a model is named.
  bool configured() const { return !s_.files.combined.empty() || !s_.files.image.empty() || !s_.files.text.empty(); }

 private:
  /// The model and tokenizer, loaded on first use.
  const ClipModel& model() const;
  const ClipTokenizer& tokenizer() const;

  ClipSettings s_;
  nlohmann::json parameters_;
  mutable std::once_flag model_once_, tokenizer_once_;
  mutable std::unique_ptr<ClipModel> model_;
  mutable std::unique_ptr<ClipTokenizer> tokenizer_;
};

/// How to get a model, in one line (the report's note and the record's status say it).
inline constexpr const char* kClipHowTo =
    "export openai/clip-vit-large-patch14-336 to ONNX as scripts/export_clip.md says, then set "
    "metric_params.clip.model (or image_model and text_model) in the suite";

}  // namespace atlas
