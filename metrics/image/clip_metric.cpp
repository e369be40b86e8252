#include "metrics/image/clip_metric.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "engine/clip/clip_score.h"
#include "engine/io/sha256.h"

namespace atlas {
namespace {

/// The SHA-256 of a file's bytes, or "" when it cannot be read (the load then names the file).
std::string file_sha256(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return sha256_hex(bytes);
}

/// A traced view as the 8-bit RGB a PNG of it would hold.
Image8 to_image8(const Frame& f) {
  Image8 out{f.width, f.height, std::vector<uint8_t>(f.rgb.size())};
  for (size_t i = 0; i < f.rgb.size(); ++i) {
    const double v = std::isfinite(f.rgb[i]) ? std::clamp(double(f.rgb[i]), 0.0, 1.0) : 0.0;
    out.rgb[i] = uint8_t(std::lround(v * 255));
  }
  return out;
}

}  // namespace

ClipMetric::ClipMetric(const ClipSettings& s) : s_(s) {
  if (s_.rig.views < 1 || s_.size < 1 || s_.shade.spp < 1 || s_.batch < 1 || s_.threads < 1)
    throw std::invalid_argument("clip: views, size, spp, batch and threads must be at least 1");
  parameters_ = {{"model", s_.files.combined},
                 {"image_model", s_.files.image},
                 {"text_model", s_.files.text},
                 {"model_sha256", file_sha256(s_.files.combined)},
                 {"image_model_sha256", file_sha256(s_.files.image)},
                 {"text_model_sha256", file_sha256(s_.files.text)},
                 {"views", s_.rig.views},
                 {"size", s_.size},
                 {"elevation", s_.rig.elevation_deg},
                 {"distance", s_.rig.distance},
                 {"fovy", s_.rig.fovy_deg},
                 {"spp", s_.shade.spp},
                 {"background", {s_.shade.background.x(), s_.shade.background.y(), s_.shade.background.z()}},
                 {"center", "bbox"},
                 {"batch", s_.batch},
                 {"threads", s_.threads},
                 {"onnxruntime", clip_runtime_version()},
                 {"score", "100 * cos(image embedding, text embedding), mean over views"}};
}

std::vector<std::string> ClipMetric::keys() const { return {"clip_score", "clip_scores", "clip_status", "clip_model"}; }

const ClipModel& ClipMetric::model() const {
  std::call_once(model_once_, [this] { model_ = std::make_unique<ClipModel>(s_.files, ClipModelOptions{s_.threads}); });
  return *model_;
}

const ClipTokenizer& ClipMetric::tokenizer() const {
  std::call_once(tokenizer_once_, [this] { tokenizer_ = std::make_unique<ClipTokenizer>(s_.vocabulary); });
  return *tokenizer_;
}

nlohmann::json ClipMetric::evaluate(const MetricInput& in) const {
  nlohmann::json out = {
      {"clip_score", nullptr}, {"clip_scores", nullptr}, {"clip_status", ""}, {"clip_model", nullptr}};
  if (!configured()) {
    out["clip_status"] = "not configured";
    return out;
  }
  if (!clip_runtime_built()) {
    out["clip_status"] = "not built";
    return out;
  }
  if (in.prompt.empty()) {
    out["clip_status"] = "no prompt";
    return out;
  }
  const ClipModel& m = model();
  const std::vector<int64_t> tokens = tokenizer().tokenize(in.prompt);
  std::vector<std::string> warnings;
  const RenderScene scene(in.upright, &warnings);
  const Eigen::Vector3d centre =
      0.5 * (in.upright.V.colwise().minCoeff() + in.upright.V.colwise().maxCoeff()).transpose();
  std::vector<Image8> views;
  for (const Camera& c : orbit_cameras(s_.rig, centre, s_.size, s_.size)) {
    ShadeSettings shade = s_.shade;
    shade.depth = false;
    views.push_back(to_image8(render_view(scene, c, shade)));
  }
  const ClipScores s = clip_scores(m, tokens, views, s_.batch);
  out["clip_score"] = s.mean;
  out["clip_scores"] = s.per_view;
  out["clip_status"] = "scored";
  out["clip_model"] = m.layout() + ", S = " + std::to_string(m.image_size());
  return out;
}

}  // namespace atlas
