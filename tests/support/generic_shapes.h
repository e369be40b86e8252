// Test solids for the Atlas3D losses beyond tests/support/shapes.h: an egg and seeded, randomly
// perturbed copies of a mesh (generic positions: unique minima, no term at a kink).
#pragma once

#include <cstdint>

#include "engine/mesh/mesh.h"

namespace atlas::test {

/// An egg standing on its pointed tip at the origin: a geodesic sphere (`levels` subdivisions)
/// turned so that one vertex is its south pole (vertex 0, the tip, the single lowest vertex),
/// stretched to `height` along z and `width` across, narrower towards the bottom.
Mesh egg(double width, double height, int levels);

/// A copy of m with every vertex coordinate moved by an independent uniform draw in
/// [-amplitude, amplitude], reproducible from `seed` on every platform (own mapping of mt19937_64
/// bits, not std::uniform_real_distribution).
Mesh perturbed(const Mesh& m, double amplitude, std::uint64_t seed);

}  // namespace atlas::test
