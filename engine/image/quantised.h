// Float channels in [0, 1] as the unsigned integers an 8- or 16-bit image file stores.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace atlas {

/// Each value clamped to [0, 1] and rounded to the nearest of T's levels (0 .. max of T); a
/// value that is not finite becomes 0. What write_image stores, so an image in memory and its file
/// hold the same numbers.
template <class T>
std::vector<T> quantised(const std::vector<float>& values) {
  const double max = std::numeric_limits<T>::max();
  std::vector<T> out(values.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const double v = std::isfinite(values[i]) ? std::clamp(double(values[i]), 0.0, 1.0) : 0.0;
    out[i] = T(std::lround(v * max));
  }
  return out;
}

}  // namespace atlas
