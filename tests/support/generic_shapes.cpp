#include "tests/support/generic_shapes.h"

#include <random>

#include <Eigen/Geometry>

#include "tests/support/shapes.h"

namespace atlas::test {

Mesh egg(double width, double height, int levels) {
  // Turn an icosahedron vertex (vertex 0 survives every subdivision) to the south pole: the tip.
  Mesh m = sphere(1.0, levels);
  const Eigen::Vector3d v0 = m.V.row(0).transpose();
  m = rotated(m, Eigen::Quaterniond::FromTwoVectors(v0, -Eigen::Vector3d::UnitZ()).toRotationMatrix());
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const double t = m.V(i, 2);  // -1 at the tip, +1 at the blunt end
    const double taper = 1.0 + 0.2 * t;
    m.V(i, 0) *= 0.5 * width * taper;
    m.V(i, 1) *= 0.5 * width * taper;
    m.V(i, 2) = 0.5 * height * (t + 1.0);
  }
  return m;
}

Mesh perturbed(const Mesh& m, double amplitude, std::uint64_t seed) {
  std::mt19937_64 bits(seed);
  Mesh out = m;
  for (Eigen::Index i = 0; i < out.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double u = double(bits() >> 11) * 0x1.0p-53;  // [0, 1)
      out.V(i, k) += amplitude * (2.0 * u - 1.0);
    }
  return out;
}

}  // namespace atlas::test
