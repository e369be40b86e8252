#include "engine/mesh/mass_properties.h"

#include <cmath>

#include <Eigen/Dense>

#include "engine/mesh/face_sums.h"

namespace atlas {

MassProperties exact_mass_properties(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density) {
  // Integrals are taken about the vertex mean so that far-from-origin meshes lose no precision.
  const Eigen::RowVector3d origin = V.colwise().mean();
  double vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T over the solid
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - origin).transpose();
    const Eigen::Vector3d b = (V.row(F(f, 1)) - origin).transpose();
    const Eigen::Vector3d c = (V.row(F(f, 2)) - origin).transpose();
    const double v = a.dot(b.cross(c)) / 6.0;  // signed volume of the tetrahedron (0, a, b, c)
    const Eigen::Vector3d s = a + b + c;
    vol += v;
    first += v * s / 4.0;
    second += (v / 20.0) * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (vol < 0) {  // wound inside out as a whole: the same solid, integrals negated
    vol = -vol;
    first = -first;
    second = -second;
  }
  MassProperties mp;
  mp.volume = vol;
  mp.mass = density * vol;
  if (vol <= 0) return mp;
  const Eigen::Vector3d c = first / vol;
  const Eigen::Matrix3d about_com = second - vol * c * c.transpose();
  mp.com = origin.transpose() + c;
  mp.inertia = density * (about_com.trace() * Eigen::Matrix3d::Identity() - about_com);
  return mp;
}

namespace {

typedef double Lanes2 __attribute__((vector_size(16)));

/// The face sums of (V, F): four faces at a time where the CPU has AVX2, else two.
FaceSums face_sums(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density, const Eigen::Vector3d& about,
                   bool inertia) {
  FaceSumInput in;
  for (int k = 0; k < 3; ++k) {
    in.xyz[k] = V.col(k).data();
    in.corner[k] = F.col(k).data();
    in.about[k] = about[k];
  }
  in.faces = static_cast<long>(F.rows());
  const Eigen::Vector3d mean = V.colwise().mean().transpose();
  for (int k = 0; k < 3; ++k) in.mean[k] = mean[k];
  in.density = density;
  in.inertia = inertia;
#if defined(__x86_64__) && defined(__GNUC__)
  if (__builtin_cpu_supports("avx2")) return face_sums_avx2(in);
#endif
  return face_sums_lanes<Lanes2, 2>(in);
}

/// about + first / vol, or the vertex mean of V when the signed volume is zero.
Eigen::Vector3d centroid_of(const FaceSums& sums, const Eigen::MatrixX3d& V, const Eigen::Vector3d& about) {
  if (sums.signed_volume == 0) return V.colwise().mean().transpose();
  return about + Eigen::Vector3d(sums.first[0], sums.first[1], sums.first[2]) / sums.signed_volume;
}

}  // namespace

Eigen::Vector3d signed_volume_centroid(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                       const Eigen::Vector3d& about) {
  return centroid_of(face_sums(V, F, 0.0, about, false), V, about);
}

MassProperties atlas3d_mass_properties(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density,
                                       const Eigen::Vector3d& about) {
  const FaceSums sums = face_sums(V, F, density, about, true);
  MassProperties mp;
  mp.volume = sums.volume;
  mp.mass = density * sums.volume;
  mp.com = centroid_of(sums, V, about);
  const double* I = sums.inertia;
  mp.inertia << I[0], I[1], I[2], I[1], I[3], I[4], I[2], I[4], I[5];
  return mp;
}

}  // namespace atlas
