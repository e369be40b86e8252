// CLIP's image preprocessing as the reference does it (Pillow's bicubic resize of the shorter
// side to S, centre crop S x S, values to [0, 1], normalised with CLIP's mean and std), so that
// scores match the reference on the same image files.
#pragma once

#include <array>

#include "engine/image/image.h"

namespace atlas {

/// CLIP's per-channel normalisation (docs/protocol.md §3.5).
inline constexpr std::array<float, 3> kClipMean{0.48145466f, 0.4578275f, 0.40821073f};
inline constexpr std::array<float, 3> kClipStd{0.26862954f, 0.26130258f, 0.27577711f};

/// Pillow's Image.resize(..., BICUBIC) of 8-bit RGB: separable cubic convolution (a = -0.5)
/// whose support widens by the scale factor when shrinking (antialiasing), weights normalised
/// per output pixel and held in 22-bit fixed point, rounded and clamped to 0..255 after each
/// pass, horizontal pass first. The same size returns a copy. Throws std::invalid_argument for
/// an empty image or size.
Image8 resize_bicubic(const Image8& in, int width, int height);

/// The size the shorter side becomes `side` at, the other side truncated as the reference does.
std::array<int, 2> resized_size(int width, int height, int side);

/// CLIP's input for one image: resize_bicubic to resized_size, centre crop side x side (offset
/// round((size - side) / 2), halves to even, as torchvision's CenterCrop), / 255, minus kClipMean,
/// over kClipStd. Writes 3 * side * side floats, channel-major (CHW), to `out`.
void clip_preprocess(const Image8& in, int side, float* out);

}  // namespace atlas
