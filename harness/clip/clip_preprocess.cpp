#include "clip/clip_preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace atlas {
namespace {

constexpr int kPrecisionBits = 32 - 8 - 2;  // Pillow's fixed point for 8-bit images

/// The cubic convolution kernel with a = -0.5 (Keys), support 2.
double cubic(double x) {
  constexpr double a = -0.5;
  x = std::fabs(x);
  if (x < 1.0) return ((a + 2.0) * x - (a + 3.0)) * x * x + 1.0;
  if (x < 2.0) return (((x - 5.0) * x + 8.0) * x - 4.0) * a;
  return 0.0;
}

/// Per output index: the first input index and the fixed-point weights of the inputs from there.
struct Taps {
  std::vector<int> first;
  std::vector<std::vector<int32_t>> weights;
};

Taps taps(int in_size, int out_size) {
  const double scale = double(in_size) / out_size;
  const double filter_scale = std::max(scale, 1.0);
  const double support = 2.0 * filter_scale;
  const double inverse = 1.0 / filter_scale;
  Taps t;
  t.first.resize(size_t(out_size));
  t.weights.resize(size_t(out_size));
  for (int o = 0; o < out_size; ++o) {
    const double centre = (o + 0.5) * scale;
    const int lo = std::max(0, int(centre - support + 0.5));
    const int hi = std::min(in_size, int(centre + support + 0.5));
    std::vector<double> w;
    double sum = 0;
    for (int i = lo; i < hi; ++i) {
      w.push_back(cubic((i - centre + 0.5) * inverse));
      sum += w.back();
    }
    std::vector<int32_t>& fixed = t.weights[size_t(o)];
    for (double v : w) {
      const double k = sum != 0.0 ? v / sum : v;
      fixed.push_back(int32_t(k < 0 ? -0.5 + k * (1 << kPrecisionBits) : 0.5 + k * (1 << kPrecisionBits)));
    }
    t.first[size_t(o)] = lo;
  }
  return t;
}

uint8_t clamp8(int32_t acc) {
  const int32_t v = acc >> kPrecisionBits;  // arithmetic shift: floor
  return uint8_t(std::clamp(v, 0, 255));
}

/// One pass along x (along_x) or y with the taps of that axis.
Image8 pass(const Image8& in, int out_w, int out_h, const Taps& t, bool along_x) {
  Image8 out{out_w, out_h, std::vector<uint8_t>(size_t(out_w) * out_h * 3)};
  for (int y = 0; y < out_h; ++y) {
    for (int x = 0; x < out_w; ++x) {
      const int o = along_x ? x : y;
      const auto& w = t.weights[size_t(o)];
      for (int c = 0; c < 3; ++c) {
        int32_t acc = 1 << (kPrecisionBits - 1);
        for (size_t k = 0; k < w.size(); ++k) {
          const int i = t.first[size_t(o)] + int(k);
          const size_t p = along_x ? size_t(y) * in.width + i : size_t(i) * in.width + x;
          acc += int32_t(in.rgb[3 * p + c]) * w[k];
        }
        out.rgb[(size_t(y) * out_w + x) * 3 + c] = clamp8(acc);
      }
    }
  }
  return out;
}

}  // namespace

Image8 resize_bicubic(const Image8& in, int width, int height) {
  if (in.width < 1 || in.height < 1 || in.rgb.size() != size_t(in.width) * in.height * 3)
    throw std::invalid_argument("resize: the image is empty or its pixel count is wrong");
  if (width < 1 || height < 1) throw std::invalid_argument("resize: the new size must be at least 1 x 1");
  Image8 out = in;
  if (width != in.width) out = pass(out, width, out.height, taps(in.width, width), true);
  if (height != in.height) out = pass(out, out.width, height, taps(in.height, height), false);
  return out;
}

std::array<int, 2> resized_size(int width, int height, int side) {
  if (width < 1 || height < 1 || side < 1) throw std::invalid_argument("resize: sizes must be positive");
  if (height < width) return {int(double(side) * width / height), side};
  return {side, int(double(side) * height / width)};
}

void clip_preprocess(const Image8& in, int side, float* out) {
  const auto [w, h] = resized_size(in.width, in.height, side);
  const Image8 r = resize_bicubic(in, w, h);
  const int top = int(std::nearbyint((h - side) / 2.0));  // rounds halves to even, as Python's round
  const int left = int(std::nearbyint((w - side) / 2.0));
  const size_t plane = size_t(side) * side;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int c = 0; c < 3; ++c) {
        const float v = float(r.rgb[(size_t(y + top) * r.width + (x + left)) * 3 + c]) / 255.f;
        out[c * plane + size_t(y) * side + x] = (v - kClipMean[size_t(c)]) / kClipStd[size_t(c)];
      }
}

}  // namespace atlas
