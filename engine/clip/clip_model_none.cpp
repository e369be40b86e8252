// ClipModel in a build without ONNX Runtime: every use says how to get it.
#include <stdexcept>

#include "engine/clip/clip_model.h"

namespace atlas {

bool clip_runtime_built() { return false; }

std::string clip_runtime_version() { return ""; }

struct ClipModel::Impl {};

ClipModel::ClipModel(const ClipModelFiles&, const ClipModelOptions&) {
  throw std::runtime_error("this build has no ONNX Runtime, so no CLIP: run scripts/setup.sh, then rebuild");
}

ClipModel::~ClipModel() = default;
std::string ClipModel::layout() const { return ""; }
int ClipModel::image_size() const { return 0; }
std::string ClipModel::describe() const { return ""; }
std::vector<float> ClipModel::embed_text(const std::vector<int64_t>&) const { return {}; }
std::vector<std::vector<float>> ClipModel::embed_images(const float*, int) const { return {}; }

}  // namespace atlas
