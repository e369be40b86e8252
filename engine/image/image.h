// An image in memory: float channels in [0, 1] (depth: metres), row-major from the top-left.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace atlas {

/// W by H pixels of `channels` floats each.
struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;

  /// A W x H image of `channels` channels, every value `fill`.
  static Image filled(int width, int height, int channels, float fill) {
    return {width, height, channels, std::vector<float>(std::size_t(width) * height * channels, fill)};
  }
  /// The value of channel c at pixel (x, y).
  float& at(int x, int y, int c) { return pixels[(std::size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return pixels[(std::size_t(y) * width + x) * channels + c]; }
};

/// W by H pixels of 8-bit RGB, as an image file stores them (what CLIP's preprocessing reads).
struct Image8 {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 per pixel
};

}  // namespace atlas
