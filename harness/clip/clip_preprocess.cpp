#include "clip/clip_preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

/// Per output index: the first input index and `width` fixed-point weights of the inputs from
/// there (zero past the ones that apply), in one flat array.
struct Taps {
  int width = 0;
  std::vector<int> first, count;  // count: the weights that apply (the rest are zero)
  std::vector<int32_t> weights;  // out_size * width
};

Taps taps(int in_size, int out_size) {
  const double scale = double(in_size) / out_size;
  const double filter_scale = std::max(scale, 1.0);
  const double support = 2.0 * filter_scale;
  const double inverse = 1.0 / filter_scale;
  Taps t;
  t.width = int(std::ceil(support)) * 2 + 1;
  t.first.resize(size_t(out_size));
  t.count.resize(size_t(out_size));
  t.weights.assign(size_t(out_size) * size_t(t.width), 0);
  std::vector<double> w(size_t(t.width));
  for (int o = 0; o < out_size; ++o) {
    const double centre = (o + 0.5) * scale;
    const int lo = std::max(0, int(centre - support + 0.5));
    const int hi = std::min(in_size, int(centre + support + 0.5));
    double sum = 0;
    for (int i = lo; i < hi; ++i) sum += (w[size_t(i - lo)] = cubic((i - centre + 0.5) * inverse));
    int32_t* fixed = &t.weights[size_t(o) * size_t(t.width)];
    for (int i = lo; i < hi; ++i) {
      const double k = sum != 0.0 ? w[size_t(i - lo)] / sum : w[size_t(i - lo)];
      fixed[i - lo] = int32_t(k < 0 ? -0.5 + k * (1 << kPrecisionBits) : 0.5 + k * (1 << kPrecisionBits));
    }
    t.first[size_t(o)] = lo;
    t.count[size_t(o)] = std::max(0, hi - lo);
  }
  return t;
}

uint8_t clamp8(int32_t acc) {
  const int32_t v = acc >> kPrecisionBits;  // arithmetic shift: floor
  return uint8_t(std::clamp(v, 0, 255));
}

/// 8 lanes of 32-bit sums, and 8 bytes.
typedef int32_t Lanes __attribute__((vector_size(32)));
typedef uint8_t Bytes __attribute__((vector_size(8)));

/// dst[i] = clamp8(rounding + sum_k src[k][i] * w[k]) for i < count: one output line of the
/// resampler, 8 values at a time in registers; built also for AVX2 (whole numbers, so every build
/// gives the same bytes).
__attribute__((target_clones("avx2", "default"))) void filter_line(const uint8_t* const* src, const int32_t* w, int taps,
                                                                    size_t count, uint8_t* dst) {
  constexpr int32_t kHalf = 1 << (kPrecisionBits - 1);
  size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    Lanes acc = {kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf};
    for (int k = 0; k < taps; ++k) {
      const uint8_t* s = src[k] + i;
      const Lanes v = {s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
      acc += v * w[k];
    }
    acc >>= kPrecisionBits;  // arithmetic: floor
    acc = acc < 0 ? 0 : acc;
    acc = acc > 255 ? 255 : acc;
    const Bytes out = __builtin_convertvector(acc, Bytes);
    std::memcpy(dst + i, &out, sizeof out);
  }
  for (; i < count; ++i) {
    int32_t a = kHalf;
    for (int k = 0; k < taps; ++k) a += int32_t(src[k][i]) * w[k];
    dst[i] = clamp8(a);
  }
}

/// A pass across the lines of an array of lines of `length` pixels, stored line after line: each output line o is the weighted sum of input lines first[o], first[o] + 1, ...
std::vector<uint8_t> filter_lines(const std::vector<uint8_t>& in, int length, int out_lines, const Taps& t) {
  const size_t stride = size_t(length) * 3;
  std::vector<uint8_t> out(stride * size_t(out_lines));
  std::vector<const uint8_t*> src(size_t(t.width));
  for (int o = 0; o < out_lines; ++o) {
    const int n = t.count[size_t(o)];
    for (int k = 0; k < n; ++k) src[size_t(k)] = &in[size_t(t.first[size_t(o)] + k) * stride];
    filter_line(src.data(), &t.weights[size_t(o) * size_t(t.width)], n, stride, &out[size_t(o) * stride]);
  }
  return out;
}

/// Resamples every row to `out_w` pixels, two rows at a time (they share the weights).
Image8 horizontal(const Image8& in, int out_w, const Taps& t) {
  constexpr int32_t kHalf = 1 << (kPrecisionBits - 1);
  Image8 out{out_w, in.height, std::vector<uint8_t>(size_t(out_w) * in.height * 3)};
  const size_t in_stride = size_t(in.width) * 3, out_stride = size_t(out_w) * 3;
  for (int y = 0; y < in.height; y += 2) {
    const bool pair = y + 1 < in.height;
    const uint8_t* row0 = &in.rgb[size_t(y) * in_stride];
    const uint8_t* row1 = pair ? row0 + in_stride : row0;
    uint8_t* dst0 = &out.rgb[size_t(y) * out_stride];
    uint8_t* dst1 = pair ? dst0 + out_stride : dst0;
    for (int x = 0; x < out_w; ++x) {
      const int32_t* w = &t.weights[size_t(x) * size_t(t.width)];
      const size_t first = size_t(t.first[size_t(x)]) * 3;
      const uint8_t* p = row0 + first;
      const uint8_t* q = row1 + first;
      int32_t r0 = kHalf, g0 = kHalf, b0 = kHalf, r1 = kHalf, g1 = kHalf, b1 = kHalf;
      for (int k = 0, n = t.count[size_t(x)]; k < n; ++k, p += 3, q += 3) {
        const int32_t wk = w[k];
        r0 += int32_t(p[0]) * wk, g0 += int32_t(p[1]) * wk, b0 += int32_t(p[2]) * wk;
        r1 += int32_t(q[0]) * wk, g1 += int32_t(q[1]) * wk, b1 += int32_t(q[2]) * wk;
      }
      dst1[3 * x] = clamp8(r1), dst1[3 * x + 1] = clamp8(g1), dst1[3 * x + 2] = clamp8(b1);
      dst0[3 * x] = clamp8(r0), dst0[3 * x + 1] = clamp8(g0), dst0[3 * x + 2] = clamp8(b0);
    }
  }
  return out;
}

/// Resamples every column to `out_h` pixels.
Image8 vertical(const Image8& in, int out_h, const Taps& t) {
  return {in.width, out_h, filter_lines(in.rgb, in.width, out_h, t)};
}

}  // namespace

Image8 resize_bicubic(const Image8& in, int width, int height) {
  if (in.width < 1 || in.height < 1 || in.rgb.size() != size_t(in.width) * in.height * 3)
    throw std::invalid_argument("resize: the image is empty or its pixel count is wrong");
  if (width < 1 || height < 1) throw std::invalid_argument("resize: the new size must be at least 1 x 1");
  if (width == in.width && height == in.height) return in;
  if (width == in.width) return vertical(in, height, taps(in.height, height));
  const Image8 rows = horizontal(in, width, taps(in.width, width));
  if (height == in.height) return rows;
  return vertical(rows, height, taps(in.height, height));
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
  static const std::array<std::array<float, 256>, 3> normalised = [] {  // every 8-bit value, per channel
    std::array<std::array<float, 256>, 3> t{};
    for (size_t c = 0; c < 3; ++c)
      for (int v = 0; v < 256; ++v) t[c][size_t(v)] = (float(v) / 255.f - kClipMean[c]) / kClipStd[c];
    return t;
  }();
  const size_t plane = size_t(side) * side;
  for (int y = 0; y < side; ++y) {
    const uint8_t* src = &r.rgb[(size_t(y + top) * r.width + left) * 3];
    for (int x = 0; x < side; ++x, src += 3)
      for (size_t c = 0; c < 3; ++c) out[c * plane + size_t(y) * side + x] = normalised[c][src[c]];
  }
}

}  // namespace atlas
