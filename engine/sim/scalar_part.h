// The plain double inside a scalar type the step is templated on (double itself, or a Jet's value).
#pragma once

#include <type_traits>

namespace atlas {

/// The value of a double is itself; of a dual number (ceres::Jet, whose value is the member `a`),
/// its value part.
template <class T>
double scalar_part(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;
  }
}

}  // namespace atlas
