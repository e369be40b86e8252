#include "engine/mesh/mass_properties.h"

#include <cmath>

#include <Eigen/Dense>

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

Eigen::Vector3d signed_volume_centroid(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                       const Eigen::Vector3d& about) {
  double vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - about;
    const Eigen::Vector3d b = V.row(F(f, 1)).transpose() - about;
    const Eigen::Vector3d c = V.row(F(f, 2)).transpose() - about;
    const double s = a.cross(b).dot(c) / 6.0;
    vol += s;
    first += s * (a + b + c) / 4.0;
  }
  if (vol == 0) return V.colwise().mean().transpose();
  return about + first / vol;
}

MassProperties atlas3d_mass_properties(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density,
                                       const Eigen::Vector3d& about) {
  const Eigen::Vector3d mean = V.colwise().mean().transpose();
  const double alpha = std::sqrt(5.0) / 5.0;  // quadrature points at m_T + (v_k - m_T)/sqrt(5)
  double vol = 0;
  // Each quadrature point adds w (|d|^2 I - d d^T). The tensor is symmetric, so only its upper
  // triangle is summed (entry by entry the same operations in the same order as the full tensor).
  double i00 = 0, i01 = 0, i02 = 0, i11 = 0, i12 = 0, i22 = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p = V.row(F(f, 0)).transpose();
    const Eigen::Vector3d q = V.row(F(f, 1)).transpose();
    const Eigen::Vector3d r = V.row(F(f, 2)).transpose();
    // det [a b c], term by term as Eigen's 3 x 3 determinant takes it (the same value, bit for bit)
    const Eigen::Vector3d a = p - mean, b = q - mean, c = r - mean;
    const double det = a[0] * (b[1] * c[2] - c[1] * b[2]) - b[0] * (a[1] * c[2] - c[1] * a[2]) +
                       c[0] * (a[1] * b[2] - b[1] * a[2]);
    const double v = std::abs(det) / 6.0;  // unsigned, as Warp takes it
    vol += v;
    const Eigen::Vector3d mid = (mean + p + q + r) / 4.0;
    const Eigen::Vector3d off = mid - mean;
    const double w = density * v / 4.0;
    for (const Eigen::Vector3d* corner : {&p, &q, &r, &mean}) {
      const Eigen::Vector3d d = alpha * (*corner - mid) + off;
      const double s = d.squaredNorm();
      i00 += w * (s * 1.0 - d[0] * d[0]);
      i01 += w * (s * 0.0 - d[0] * d[1]);
      i02 += w * (s * 0.0 - d[0] * d[2]);
      i11 += w * (s * 1.0 - d[1] * d[1]);
      i12 += w * (s * 0.0 - d[1] * d[2]);
      i22 += w * (s * 1.0 - d[2] * d[2]);
    }
  }
  MassProperties mp;
  mp.volume = vol;
  mp.mass = density * vol;
  mp.com = signed_volume_centroid(V, F, about);
  mp.inertia << i00, i01, i02, i01, i11, i12, i02, i12, i22;
  return mp;
}

}  // namespace atlas
