#include "engine/clip/clip_preprocess.h"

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
  std::vector<int32_t> weights;   // out_size * width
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

// The two helpers take and give vectors through references: a 32-byte vector passed by value
// has another ABI with AVX than without, which clang refuses in the default clone.

/// 8 bytes as 8 lanes into `out` (written element by element, which the compiler turns into one
/// widening load; a converted 8-byte vector is not).
__attribute__((always_inline)) inline void widen(const uint8_t* s, Lanes& out) {
  out = Lanes{s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]};
}

/// Writes to dst the clamped bytes of 8 sums (lanes already shifted): byte 4i of lane i, by a
/// shuffle rather than lane by lane.
__attribute__((always_inline)) inline void pack_bytes(const Lanes& sums, uint8_t* dst) {
  Lanes a = sums < 0 ? 0 : sums;
  a = a > 255 ? 255 : a;
  typedef uint8_t Bytes32 __attribute__((vector_size(32)));
  const Bytes32 b = reinterpret_cast<Bytes32&>(a);
  const Bytes out = __builtin_shufflevector(b, b, 0, 4, 8, 12, 16, 20, 24, 28);
  std::memcpy(dst, &out, sizeof out);
}

/// dst[i] = clamp8(rounding + sum_k src[k][i] * w[k]) for i < count: one output line of the
/// resampler, 8 values at a time in registers; built also for AVX2 (whole numbers, so every build
/// gives the same bytes).
__attribute__((target_clones("avx2", "default"))) void filter_line(const uint8_t* const* src, const int32_t* w,
                                                                   int taps, size_t count, uint8_t* dst) {
  constexpr int32_t kHalf = 1 << (kPrecisionBits - 1);
  size_t i = 0;
  for (; i + 32 <= count; i += 32) {  // four vectors per tap: one weight broadcast serves 32 values
    Lanes acc[4];
    for (Lanes& a : acc) a = Lanes{kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf};
    for (int k = 0; k < taps; ++k) {
      const uint8_t* s = src[k] + i;
      for (int q = 0; q < 4; ++q) {
        Lanes v;
        widen(s + 8 * q, v);
        acc[q] += v * w[k];
      }
    }
    for (int q = 0; q < 4; ++q) pack_bytes(acc[q] >> kPrecisionBits, dst + i + 8 * q);  // arithmetic: floor
  }
  for (; i + 8 <= count; i += 8) {
    Lanes acc = {kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf};
    for (int k = 0; k < taps; ++k) {
      Lanes v;
      widen(src[k] + i, v);
      acc += v * w[k];
    }
    pack_bytes(acc >> kPrecisionBits, dst + i);  // arithmetic: floor
  }
  for (; i < count; ++i) {
    int32_t a = kHalf;
    for (int k = 0; k < taps; ++k) a += int32_t(src[k][i]) * w[k];
    dst[i] = clamp8(a);
  }
}

/// Each output line o of a pass across lines of `stride` bytes: the weighted sum of input lines
/// first[o], first[o] + 1, ...
std::vector<uint8_t> filter_lines(const uint8_t* in, size_t stride, int out_lines, const Taps& t) {
  std::vector<uint8_t> out(stride * size_t(out_lines));
  std::vector<const uint8_t*> src(size_t(t.width));
  for (int o = 0; o < out_lines; ++o) {
    const int n = t.count[size_t(o)];
    for (int k = 0; k < n; ++k) src[size_t(k)] = in + size_t(t.first[size_t(o)] + k) * stride;
    filter_line(src.data(), &t.weights[size_t(o) * size_t(t.width)], n, stride, &out[size_t(o) * stride]);
  }
  return out;
}

/// 16 bytes, and the same register read as 8 and 4 wider values.
typedef uint8_t V16x8 __attribute__((vector_size(16)));
typedef uint16_t V8x16 __attribute__((vector_size(16)));
typedef uint32_t V4x32 __attribute__((vector_size(16)));

/// Reads 8 rows of 8 bytes (row r at src + r * src_stride) and writes them transposed to `out`:
/// byte 8c + r of it is byte c of row r. Three rounds of interleaving, bytes then pairs then
/// quadruples, each a plain unpack instruction.
__attribute__((always_inline)) inline void transpose_block(const uint8_t* src, size_t src_stride, uint8_t* out) {
  typedef uint64_t V2x64 __attribute__((vector_size(16)));
  V16x8 row[8];
  for (int r = 0; r < 8; ++r) {  // one 8-byte load into the low half
    uint64_t q;
    std::memcpy(&q, src + size_t(r) * src_stride, 8);
    const V2x64 wide{q, 0};
    std::memcpy(&row[r], &wide, sizeof wide);
  }
  V8x16 pairs[4];  // rows 2i and 2i + 1 interleaved byte by byte
  for (int i = 0; i < 4; ++i) {
    const V16x8 x =
        __builtin_shufflevector(row[2 * i], row[2 * i + 1], 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
    std::memcpy(&pairs[i], &x, sizeof x);
  }
  V4x32 quads[4];  // rows 0-3 or 4-7, columns 0-3 or 4-7
  for (int h = 0; h < 2; ++h) {
    const V8x16 lo = __builtin_shufflevector(pairs[2 * h], pairs[2 * h + 1], 0, 8, 1, 9, 2, 10, 3, 11);
    const V8x16 hi = __builtin_shufflevector(pairs[2 * h], pairs[2 * h + 1], 4, 12, 5, 13, 6, 14, 7, 15);
    std::memcpy(&quads[2 * h], &lo, sizeof lo);
    std::memcpy(&quads[2 * h + 1], &hi, sizeof hi);
  }
  const V4x32 cols[4] = {
      __builtin_shufflevector(quads[0], quads[2], 0, 4, 1, 5), __builtin_shufflevector(quads[0], quads[2], 2, 6, 3, 7),
      __builtin_shufflevector(quads[1], quads[3], 0, 4, 1, 5), __builtin_shufflevector(quads[1], quads[3], 2, 6, 3, 7)};
  std::memcpy(out, cols, sizeof cols);
}

/// The horizontal pass over a group of up to 8 rows at once, row r of the group in lane r: the
/// rows' pixels are first laid out channel value by channel value with the 8 rows side by side
/// (`lanes`, 3 * in_w * 8 values), then each output pixel is the weighted sum of its taps' lane
/// vectors. Writes the group's rows of the three planes (whole numbers, so every build gives the
/// same bytes).
__attribute__((target_clones("avx2", "default"))) void filter_row_group(const uint8_t* in, int in_w, int rows,
                                                                        const Taps& t, int out_w, int32_t* lanes,
                                                                        uint8_t* staging, uint8_t* const planes[3]) {
  constexpr int32_t kHalf = 1 << (kPrecisionBits - 1);
  const size_t in_stride = size_t(in_w) * 3;
  if (rows == 8) {  // 8 x 8 blocks of bytes transposed, then widened
    size_t x = 0;
    for (; x + 8 <= in_stride; x += 8) {
      uint8_t b[64];
      transpose_block(in + x, in_stride, b);
      for (int k = 0; k < 64; k += 8) {
        Lanes v;
        widen(b + k, v);
        std::memcpy(&lanes[8 * x + size_t(k)], &v, sizeof v);
      }
    }
    for (; x < in_stride; ++x)
      for (int r = 0; r < 8; ++r) lanes[8 * x + size_t(r)] = in[size_t(r) * in_stride + x];
  } else {
    for (int r = 0; r < 8; ++r) {
      const uint8_t* row = in + size_t(std::min(r, rows - 1)) * in_stride;  // a short group repeats its last row
      for (size_t x = 0; x < in_stride; ++x) lanes[8 * x + size_t(r)] = row[x];
    }
  }
  for (int o = 0; o < out_w; ++o) {
    const int32_t* w = &t.weights[size_t(o) * size_t(t.width)];
    const int32_t* src = &lanes[size_t(t.first[size_t(o)]) * 24];
    Lanes acc[3];
    for (Lanes& a : acc) a = Lanes{kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf, kHalf};
    for (int k = 0, n = t.count[size_t(o)]; k < n; ++k, src += 24)
      for (int c = 0; c < 3; ++c) {
        Lanes v;
        std::memcpy(&v, src + 8 * c, sizeof v);
        acc[c] += v * w[k];
      }
    for (int c = 0; c < 3; ++c) {
      pack_bytes(acc[c] >> kPrecisionBits, staging + (size_t(c) * out_w + size_t(o)) * 8);  // arithmetic: floor
    }
  }
  for (int c = 0; c < 3; ++c) {
    const uint8_t* from = staging + size_t(c) * out_w * 8;
    int o = 0;
    if (rows == 8)
      for (; o + 8 <= out_w; o += 8) {  // 8 outputs of 8 rows: one block transposed
        uint8_t b[64];
        transpose_block(from + 8 * size_t(o), 8, b);
        for (int r = 0; r < 8; ++r) std::memcpy(planes[c] + size_t(r) * out_w + size_t(o), b + 8 * r, 8);
      }
    for (int r = 0; r < rows; ++r)
      for (int q = o; q < out_w; ++q) planes[c][size_t(r) * out_w + size_t(q)] = from[8 * size_t(q) + size_t(r)];
  }
}

/// An 8-bit RGB image as three planes of width x height bytes, red, green, blue.
struct Planes {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // plane after plane
  const uint8_t* plane(int c) const { return &rgb[size_t(c) * width * height]; }
};

/// Pillow's resize of `in` to width x height, in planes (the same size: only split into planes).
Planes resize_planes(const Image8& in, int width, int height) {
  if (in.width < 1 || in.height < 1 || in.rgb.size() != size_t(in.width) * in.height * 3)
    throw std::invalid_argument("resize: the image is empty or its pixel count is wrong");
  if (width < 1 || height < 1) throw std::invalid_argument("resize: the new size must be at least 1 x 1");
  Planes rows{width, in.height, std::vector<uint8_t>(size_t(3) * width * in.height)};
  const size_t in_plane = size_t(width) * in.height;
  if (width == in.width) {
    for (size_t p = 0; p < in_plane; ++p)
      for (size_t c = 0; c < 3; ++c) rows.rgb[c * in_plane + p] = in.rgb[3 * p + c];
  } else {
    const Taps t = taps(in.width, width);
    std::vector<int32_t> lanes(size_t(in.width) * 3 * 8);
    std::vector<uint8_t> staging(size_t(width) * 3 * 8);
    for (int y = 0; y < in.height; y += 8) {
      const size_t at = size_t(y) * width;
      uint8_t* const planes[3] = {&rows.rgb[at], &rows.rgb[in_plane + at], &rows.rgb[2 * in_plane + at]};
      filter_row_group(&in.rgb[size_t(y) * in.width * 3], in.width, std::min(8, in.height - y), t, width, lanes.data(),
                       staging.data(), planes);
    }
  }
  if (height == in.height) return rows;
  const Taps t = taps(in.height, height);
  Planes out{width, height, {}};
  out.rgb.reserve(size_t(3) * width * height);
  for (int c = 0; c < 3; ++c) {
    const std::vector<uint8_t> p = filter_lines(rows.plane(c), size_t(width), height, t);
    out.rgb.insert(out.rgb.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace

Image8 resize_bicubic(const Image8& in, int width, int height) {
  const Planes p = resize_planes(in, width, height);
  Image8 out{width, height, std::vector<uint8_t>(size_t(3) * width * height)};
  const size_t plane = size_t(width) * height;
  for (size_t i = 0; i < plane; ++i)
    for (size_t c = 0; c < 3; ++c) out.rgb[3 * i + c] = p.rgb[c * plane + i];
  return out;
}

std::array<int, 2> resized_size(int width, int height, int side) {
  if (width < 1 || height < 1 || side < 1) throw std::invalid_argument("resize: sizes must be positive");
  if (height < width) return {int(double(side) * width / height), side};
  return {side, int(double(side) * height / width)};
}

void clip_preprocess(const Image8& in, int side, float* out) {
  const auto [w, h] = resized_size(in.width, in.height, side);
  const Planes r = resize_planes(in, w, h);
  const int top = int(std::nearbyint((h - side) / 2.0));  // rounds halves to even, as Python's round
  const int left = int(std::nearbyint((w - side) / 2.0));
  static const std::array<std::array<float, 256>, 3> normalised = [] {  // every 8-bit value, per channel
    std::array<std::array<float, 256>, 3> t{};
    for (size_t c = 0; c < 3; ++c)
      for (int v = 0; v < 256; ++v) t[c][size_t(v)] = (float(v) / 255.f - kClipMean[c]) / kClipStd[c];
    return t;
  }();
  const size_t plane = size_t(side) * side;
  for (int c = 0; c < 3; ++c) {
    const std::array<float, 256>& lut = normalised[size_t(c)];
    for (int y = 0; y < side; ++y) {
      const uint8_t* src = r.plane(c) + size_t(y + top) * r.width + left;
      float* dst = out + size_t(c) * plane + size_t(y) * side;
      for (int x = 0; x < side; ++x) dst[x] = lut[src[x]];
    }
  }
}

}  // namespace atlas
