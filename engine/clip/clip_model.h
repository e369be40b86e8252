// A user-supplied CLIP export run through ONNX Runtime: separate image and text encoders, or one
// combined model in the Hugging Face exporters' layout. Names, element types and the image size
// are read from the model's own signature.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace atlas {

/// The model files: `combined`, or both `image` and `text`.
struct ClipModelFiles {
  std::string combined;
  std::string image, text;
};

/// How ONNX Runtime runs it.
struct ClipModelOptions {
  int threads = 1;  ///< ONNX Runtime's intra-op threads
};

/// True when this build has ONNX Runtime (the CLIP metric and commands need it).
bool clip_runtime_built();

/// ONNX Runtime's version ("" when not built).
std::string clip_runtime_version();

/// A loaded CLIP model. Embedding calls are safe from several threads at once.
class ClipModel {
 public:
  /// Loads and checks the model files. Throws std::invalid_argument naming the file when a model
  /// fits neither layout (listing the inputs and outputs it has) or the files are not a valid
  /// choice, and std::runtime_error when ONNX Runtime cannot load a file or is not built.
  ClipModel(const ClipModelFiles& files, const ClipModelOptions& options);
  ~ClipModel();
  ClipModel(const ClipModel&) = delete;
  ClipModel& operator=(const ClipModel&) = delete;

  /// "separate" or "combined".
  std::string layout() const;
  /// The side S of the square images the image encoder reads (224, 336, ...).
  int image_size() const;
  /// What the model was read from, its layout, names and element types (for records).
  std::string describe() const;

  /// The text embedding of one prompt's 77 token ids.
  std::vector<float> embed_text(const std::vector<int64_t>& tokens) const;
  /// The embeddings of n preprocessed images, n * 3 * S * S floats (CHW each), one row per image.
  std::vector<std::vector<float>> embed_images(const float* pixels, int n) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atlas
