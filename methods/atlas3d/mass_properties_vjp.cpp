#include "methods/atlas3d/mass_properties_vjp.h"

#include <Eigen/Geometry>
#include <ceres/jet.h>

namespace atlas {
namespace {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// One face's tetrahedron (origin, a, b, c): signed volume and first moment, Atlas3D's formula.
template <class T>
void signed_volume_moment(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c, T& s, Vec3<T>& m) {
  s = a.cross(b).dot(c) / 6.0;
  m = (a + b + c) * (s / 4.0);
}

// One face's tetrahedron: volume, first moment and second moment (integral of x x^T).
template <class T>
void tetra_integrals(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c, T& v, Vec3<T>& first,
                     Eigen::Matrix<T, 3, 3>& second) {
  v = a.dot(b.cross(c)) / 6.0;
  const Vec3<T> s = a + b + c;
  first = v * s / 4.0;
  second = (v / 20.0) * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
}

// From the total integrals (about `origin`) to (mass, com, inertia), as exact_mass_properties does.
template <class T>
void mass_from_integrals(double density, const Eigen::Vector3d& origin, const T& vol, const Vec3<T>& first,
                         const Eigen::Matrix<T, 3, 3>& second, T& mass, Vec3<T>& com, Eigen::Matrix<T, 3, 3>& I) {
  mass = density * vol;
  const Vec3<T> c = first / vol;
  const Eigen::Matrix<T, 3, 3> about = second - vol * c * c.transpose();
  com = origin.cast<T>() + c;
  I = density * (about.trace() * Eigen::Matrix<T, 3, 3>::Identity() - about);
}

// The face's three corners as a 9-variable Jet, about `origin`.
void seed_face(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index f, const Eigen::Vector3d& origin,
               Vec3<ceres::Jet<double, 9>> corner[3]) {
  using J = ceres::Jet<double, 9>;
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k < 3; ++k) corner[a][k] = J(V(F(f, a), k) - origin[k], 3 * a + k);
}

}  // namespace

void signed_volume_centroid_vjp(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Eigen::Vector3d& g_com,
                                Eigen::MatrixX3d& grad, const Eigen::Vector3d& about) {
  // Corners are read from, and the gradient gathered in, row-major copies (a vertex's three
  // coordinates in one cache line); the arithmetic is the same, so is every bit of the result.
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Rows P = V;
  auto corner = [&](Eigen::Index f, int k) -> Eigen::Vector3d {
    const Eigen::Index i = F(f, k);
    return Eigen::Vector3d(P(i, 0), P(i, 1), P(i, 2)) - about;
  };
  double S = 0;
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double s;
    Eigen::Vector3d m;
    signed_volume_moment<double>(corner(f, 0), corner(f, 1), corner(f, 2), s, m);
    S += s;
    M += m;
  }
  if (S == 0) {  // the vertex mean
    grad.rowwise() += (g_com / static_cast<double>(V.rows())).transpose();
    return;
  }
  // c = M / S: dc = (dM - c dS) / S. Per face, s = det[a, b, c] / 6 has ds/da = (b x c) / 6 (and
  // cyclically), and g . m = (s / 4) g . (a + b + c), so d(g . m)/da = (g . sigma / 4) ds/da + s g / 4.
  const Eigen::Vector3d c = M / S;
  const double gc = g_com.dot(c);
  Rows G = grad;
  auto add = [&](Eigen::Index i, const Eigen::Vector3d& v) {
    G(i, 0) += v[0];
    G(i, 1) += v[1];
    G(i, 2) += v[2];
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = corner(f, 0), b = corner(f, 1), d = corner(f, 2);
    const double s = a.cross(b).dot(d) / 6.0;
    const double k = (g_com.dot(a + b + d) / 4.0 - gc) / (6.0 * S);  // weight of each corner's cofactor
    const Eigen::Vector3d shared = (s / (4.0 * S)) * g_com;
    add(F(f, 0), k * b.cross(d) + shared);
    add(F(f, 1), k * d.cross(a) + shared);
    add(F(f, 2), k * a.cross(b) + shared);
  }
  grad = G;
}

void exact_mass_properties_vjp(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density, double g_mass,
                               const Eigen::Vector3d& g_com, const Eigen::Matrix3d& g_inertia, Eigen::MatrixX3d& grad) {
  // The result does not depend on the origin of the integrals (a closed surface), so it is held
  // fixed at the vertex mean, as exact_mass_properties takes it.
  const Eigen::Vector3d origin = V.colwise().mean().transpose();
  double vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double v;
    Eigen::Vector3d m1;
    Eigen::Matrix3d m2;
    tetra_integrals<double>(V.row(F(f, 0)).transpose() - origin, V.row(F(f, 1)).transpose() - origin,
                            V.row(F(f, 2)).transpose() - origin, v, m1, m2);
    vol += v;
    first += m1;
    second += m2;
  }
  const double sign = vol < 0 ? -1.0 : 1.0;  // wound inside out as a whole: integrals negated
  if (vol == 0) return;

  // Adjoints of the 13 totals (volume, first moment, second moment) through the final formulas.
  using J13 = ceres::Jet<double, 13>;
  J13 vj(sign * vol, 0);
  Vec3<J13> fj;
  Eigen::Matrix<J13, 3, 3> sj;
  for (int k = 0; k < 3; ++k) fj[k] = J13(sign * first[k], 1 + k);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) sj(r, c) = J13(sign * second(r, c), 4 + 3 * r + c);
  J13 mass;
  Vec3<J13> com;
  Eigen::Matrix<J13, 3, 3> I;
  mass_from_integrals(density, origin, vj, fj, sj, mass, com, I);
  Eigen::Matrix<double, 13, 1> g_tot = g_mass * mass.v;
  for (int k = 0; k < 3; ++k) g_tot += g_com[k] * com[k].v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g_tot += g_inertia(r, c) * I(r, c).v;
  g_tot *= sign;

  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Vec3<ceres::Jet<double, 9>> corner[3];
    seed_face(V, F, f, origin, corner);
    ceres::Jet<double, 9> v;
    Vec3<ceres::Jet<double, 9>> m1;
    Eigen::Matrix<ceres::Jet<double, 9>, 3, 3> m2;
    tetra_integrals(corner[0], corner[1], corner[2], v, m1, m2);
    Eigen::Matrix<double, 9, 1> local = g_tot[0] * v.v;
    for (int k = 0; k < 3; ++k) local += g_tot[1 + k] * m1[k].v;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) local += g_tot[4 + 3 * r + c] * m2(r, c).v;
    for (int a = 0; a < 3; ++a) grad.row(F(f, a)) += local.segment<3>(3 * a).transpose();
  }
}

}  // namespace atlas
