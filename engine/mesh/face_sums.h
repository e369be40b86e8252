// The Atlas3D convention's sums over a mesh's faces (engine/mesh/mass_properties.h), several faces at
// a time: one face in each lane of a small vector of doubles. Each lane goes through exactly the
// operations, in the order, that the face alone would, and the sums over faces are taken in face
// order (lane 0 first), so the results are those of a face-by-face loop, bit for bit; the lanes
// only let the arithmetic of neighbouring faces share instructions. Private to engine/mesh: the
// kernels are compiled twice, for 2 lanes (any x86-64 or other target) and, in
// face_sums_avx2.cpp, for 4 lanes on CPUs with AVX2.
#pragma once

#include <cmath>

namespace atlas {

/// Raw face sums of the Atlas3D convention (what atlas3d_mass_properties and
/// signed_volume_centroid finish).
struct FaceSums {
  double volume = 0;                       ///< sum of the unsigned tetrahedra about the vertex mean
  double inertia[6] = {0, 0, 0, 0, 0, 0};  ///< upper triangle 00 01 02 11 12 22, density included
  double signed_volume = 0;                ///< sum of s = ((a x b) . c) / 6 about `about`
  double first[3] = {0, 0, 0};             ///< sum of s (a + b + c) / 4
};

/// What the kernels read: vertex coordinates by column (X, Y, Z of n vertices), triangles by
/// column (I0, I1, I2 of m faces), the vertex mean, the centroid's origin and the density.
struct FaceSumInput {
  const double* xyz[3];
  const int* corner[3];
  long faces = 0;
  double mean[3];
  double about[3];
  double density = 0;
  bool inertia = true;  ///< false: the centroid's sums only
};

/// The 4-lane kernels (AVX2); only to be called when __builtin_cpu_supports("avx2").
FaceSums face_sums_avx2(const FaceSumInput& in);

namespace {

/// The sums of `in` with lane vector type L of W doubles.
template <class L, int W>
FaceSums face_sums_lanes(const FaceSumInput& in) {
  auto splat = [](double x) {
    L v;
    for (int j = 0; j < W; ++j) v[j] = x;
    return v;
  };
  const double alpha = std::sqrt(5.0) / 5.0;  // quadrature points at m_T + (v_k - m_T)/sqrt(5)
  L mean[3], about[3];
  for (int k = 0; k < 3; ++k) {
    mean[k] = splat(in.mean[k]);
    about[k] = splat(in.about[k]);
  }
  const L six = splat(6.0), four = splat(4.0), one = splat(1.0), zero = splat(0.0), al = splat(alpha),
          density = splat(in.density);
  FaceSums out;
  double& vol = out.volume;
  double* I = out.inertia;
  for (long f = 0; f < in.faces; f += W) {
    const int lanes = in.faces - f < W ? static_cast<int>(in.faces - f) : W;
    // Faces f .. f + lanes - 1; a short last group repeats its last face in the spare lanes.
    L p[3], q[3], r[3];
    for (int j = 0; j < W; ++j) {
      const long g = f + (j < lanes ? j : lanes - 1);
      const int a = in.corner[0][g], b = in.corner[1][g], c = in.corner[2][g];
      for (int k = 0; k < 3; ++k) {
        p[k][j] = in.xyz[k][a];
        q[k][j] = in.xyz[k][b];
        r[k][j] = in.xyz[k][c];
      }
    }
    if (in.inertia) {
      L a[3], b[3], c[3], mid[3], off[3];
      for (int k = 0; k < 3; ++k) {
        a[k] = p[k] - mean[k];
        b[k] = q[k] - mean[k];
        c[k] = r[k] - mean[k];
        mid[k] = (((mean[k] + p[k]) + q[k]) + r[k]) / four;
        off[k] = mid[k] - mean[k];
      }
      // det [a b c], term by term as Eigen's 3 x 3 determinant takes it
      const L det =
          a[0] * (b[1] * c[2] - c[1] * b[2]) - b[0] * (a[1] * c[2] - c[1] * a[2]) + c[0] * (a[1] * b[2] - b[1] * a[2]);
      L v;
      for (int j = 0; j < W; ++j) v[j] = std::abs(det[j]);  // unsigned, as Warp takes it
      v = v / six;
      const L w = density * v / four;
      const L* corners[4] = {p, q, r, mean};
      L e[4][6];
      for (int m = 0; m < 4; ++m) {
        // w (|d|^2 I - d d^T) at the quadrature point d, its upper triangle
        L d[3];
        for (int k = 0; k < 3; ++k) d[k] = al * (corners[m][k] - mid[k]) + off[k];
        const L s = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
        e[m][0] = w * (s * one - d[0] * d[0]);
        e[m][1] = w * (s * zero - d[0] * d[1]);
        e[m][2] = w * (s * zero - d[0] * d[2]);
        e[m][3] = w * (s * one - d[1] * d[1]);
        e[m][4] = w * (s * zero - d[1] * d[2]);
        e[m][5] = w * (s * one - d[2] * d[2]);
      }
      for (int j = 0; j < lanes; ++j) {
        vol += v[j];
        for (int m = 0; m < 4; ++m)
          for (int t = 0; t < 6; ++t) I[t] += e[m][t][j];
      }
    }
    // The signed-volume centroid's terms about `about`.
    L a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = p[k] - about[k];
      b[k] = q[k] - about[k];
      c[k] = r[k] - about[k];
    }
    const L x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    const L s = ((x * c[0] + y * c[1]) + z * c[2]) / six;
    L terms[3];
    for (int k = 0; k < 3; ++k) terms[k] = s * ((a[k] + b[k]) + c[k]) / four;
    for (int j = 0; j < lanes; ++j) {
      out.signed_volume += s[j];
      for (int k = 0; k < 3; ++k) out.first[k] += terms[k][j];
    }
  }
  return out;
}

}  // namespace
}  // namespace atlas
