// The plain double inside a scalar type the step is templated on (double itself, or a Jet's value).
#pragma once

namespace atlas {

/// The value of a double is itself; a differentiable scalar type adds its own overload.
inline double scalar_part(double x) { return x; }

}  // namespace atlas
