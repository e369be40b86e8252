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
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p = V.row(F(f, 0)).transpose();
    const Eigen::Vector3d q = V.row(F(f, 1)).transpose();
    const Eigen::Vector3d r = V.row(F(f, 2)).transpose();
    Eigen::Matrix3d Dm;
    Dm << p - mean, q - mean, r - mean;
    const double v = std::abs(Dm.determinant()) / 6.0;  // unsigned, as Warp takes it
    vol += v;
    const Eigen::Vector3d mid = (mean + p + q + r) / 4.0;
    const Eigen::Vector3d off = mid - mean;
    const double w = density * v / 4.0;
    for (const Eigen::Vector3d& corner : {p, q, r, mean}) {
      const Eigen::Vector3d d = alpha * (corner - mid) + off;
      inertia += w * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  }
  MassProperties mp;
  mp.volume = vol;
  mp.mass = density * vol;
  mp.com = signed_volume_centroid(V, F, about);
  mp.inertia = inertia;
  return mp;
}

}  // namespace atlas
