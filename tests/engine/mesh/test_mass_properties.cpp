// Mass properties against closed forms: box, fine sphere, box with a box cavity, torus; the
// Atlas3D convention's documented quirks; and its two-faces-at-a-time loops against a plain
// face-by-face evaluation of the same formulas, bit for bit.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/mesh/mass_properties.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

constexpr double kRho = 1000;

Eigen::Matrix3d box_inertia(double m, double a, double b, double c) {
  return (m / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
}

TEST(ExactMassProperties, BoxMatchesClosedForm) {
  const Mesh m = test::box(0.3, 0.5, 0.7, Eigen::Vector3d(1, -2, 3), 3);
  const MassProperties mp = exact_mass_properties(m.V, m.F, kRho);
  const double mass = kRho * 0.3 * 0.5 * 0.7;
  EXPECT_NEAR(mp.mass, mass, 1e-9 * mass);
  EXPECT_NEAR((mp.com - Eigen::Vector3d(1, -2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((mp.inertia - box_inertia(mass, 0.3, 0.5, 0.7)).norm(), 0, 1e-9 * mass);
}

TEST(ExactMassProperties, FineSphereApproachesBall) {
  const double r = 0.5;
  const Mesh m = test::sphere(r, 6);  // 40962 vertices
  const MassProperties mp = exact_mass_properties(m.V, m.F, kRho);
  const double vol = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(mp.volume / vol, 1.0, 1e-3);
  EXPECT_NEAR(mp.com.norm(), 0, 1e-12);
  // For the mesh's own mass the ball's 2/5 m r^2 holds to tessellation order.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.inertia(k, k) / (0.4 * mp.mass * r * r), 1.0, 1e-3);
  EXPECT_NEAR(mp.inertia(0, 1), 0, 1e-9 * mp.mass);
}

TEST(ExactMassProperties, BoxWithOffsetCavitySubtractsIt) {
  const Eigen::Vector3d ci(0.1, 0.05, -0.1);
  const Mesh outer = test::box(1.0, 0.8, 0.6);
  const Mesh inner = test::box(0.4, 0.3, 0.2, ci);
  const Mesh shell = test::merge(outer, inner, /*invert_b=*/true);
  const MassProperties mp = exact_mass_properties(shell.V, shell.F, kRho);
  const double mo = kRho * 1.0 * 0.8 * 0.6, mi = kRho * 0.4 * 0.3 * 0.2;
  EXPECT_NEAR(mp.mass, mo - mi, 1e-9 * mo);
  const Eigen::Vector3d com = (-mi * ci) / (mo - mi);
  EXPECT_NEAR((mp.com - com).norm(), 0, 1e-12);
  // Parallel-axis: I = I_outer(about com) - I_inner(about com).
  auto shifted = [](double m, const Eigen::Vector3d& d) {
    return m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  const Eigen::Matrix3d I =
      box_inertia(mo, 1.0, 0.8, 0.6) + shifted(mo, -com) - (box_inertia(mi, 0.4, 0.3, 0.2) + shifted(mi, ci - com));
  EXPECT_NEAR((mp.inertia - I).norm(), 0, 1e-9 * mo);
}

TEST(ExactMassProperties, TorusMatchesClosedForm) {
  const double R = 0.6, r = 0.2;
  const Mesh m = test::torus(R, r, 400, 200);
  const MassProperties mp = exact_mass_properties(m.V, m.F, kRho);
  const double vol = 2 * M_PI * M_PI * R * r * r;
  EXPECT_NEAR(mp.volume / vol, 1.0, 1e-3);
  EXPECT_NEAR(mp.inertia(2, 2) / (mp.mass * (R * R + 0.75 * r * r)), 1.0, 1e-3);
  EXPECT_NEAR(mp.inertia(0, 0) / (mp.mass * (0.5 * R * R + 0.625 * r * r)), 1.0, 1e-3);
}

TEST(ExactMassProperties, InsideOutMeshIsTheSameSolid) {
  const Mesh m = test::box(0.3, 0.5, 0.7);
  const Mesh flipped = test::merge(Mesh{Eigen::MatrixX3d(0, 3), Eigen::MatrixX3i(0, 3), {}, ""}, m, true);
  const MassProperties a = exact_mass_properties(m.V, m.F, kRho);
  const MassProperties b = exact_mass_properties(flipped.V, flipped.F, kRho);
  EXPECT_NEAR(a.mass, b.mass, 1e-12);
  EXPECT_NEAR((a.inertia - b.inertia).norm(), 0, 1e-12);
}

TEST(Atlas3dMassProperties, ConvexBoxAgreesWithExact) {
  // A box is star-shaped about its vertex mean, so unsigned fan volumes are the true ones, and the
  // 4-point rule integrates quadratics exactly.
  const Mesh m = test::box(0.4, 0.4, 0.8);
  const MassProperties a = atlas3d_mass_properties(m.V, m.F, kRho);
  const MassProperties e = exact_mass_properties(m.V, m.F, kRho);
  EXPECT_NEAR(a.mass, 128.0, 1e-9);
  EXPECT_NEAR((a.inertia - e.inertia).norm(), 0, 1e-9);
  EXPECT_NEAR((a.com - e.com).norm(), 0, 1e-12);
}

TEST(Atlas3dMassProperties, CavityIsAddedNotSubtracted) {
  // Warp's unsigned volumes count an inward-wound inner shell as more material: the quirk the
  // profile reproduces. The centre of mass, overwritten by the signed centroid, is the true one.
  const Eigen::Vector3d ci(0.1, 0.05, -0.1);
  const Mesh shell = test::merge(test::box(1.0, 0.8, 0.6), test::box(0.4, 0.3, 0.2, ci), true);
  const MassProperties a = atlas3d_mass_properties(shell.V, shell.F, kRho);
  const MassProperties e = exact_mass_properties(shell.V, shell.F, kRho);
  const double mo = kRho * 0.48, mi = kRho * 0.024;
  EXPECT_NEAR(a.mass, mo + mi, 1e-9 * mo);
  EXPECT_NEAR((a.com - e.com).norm(), 0, 1e-12);
}

TEST(Atlas3dMassProperties, InertiaIsAboutVertexMeanNotShifted) {
  // A cone's vertex mean is not its centroid; the profile keeps Warp's inertia about the mean.
  const Mesh m = test::cone(0.3, 0.8, 64);
  const MassProperties a = atlas3d_mass_properties(m.V, m.F, kRho);
  const MassProperties e = exact_mass_properties(m.V, m.F, kRho);
  const Eigen::Vector3d mean = m.V.colwise().mean().transpose();
  const Eigen::Vector3d d = mean - e.com;
  const Eigen::Matrix3d about_mean =
      e.inertia + e.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  EXPECT_NEAR(a.mass, e.mass, 1e-9 * e.mass);  // star-shaped about the mean: same volume
  EXPECT_NEAR((a.inertia - about_mean).norm(), 0, 1e-9 * e.mass);
  EXPECT_GT((a.inertia - e.inertia).norm(), 1e-3 * e.mass);
  EXPECT_NEAR((a.com - e.com).norm(), 0, 1e-12);
}

// The Atlas3D convention face by face, written the plain way (Eigen expressions, one face at a
// time): what the paired loops must reproduce exactly.
MassProperties atlas3d_face_by_face(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double density,
                                    const Eigen::Vector3d& about) {
  const Eigen::Vector3d mean = V.colwise().mean().transpose();
  const double alpha = std::sqrt(5.0) / 5.0;
  MassProperties mp;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p = V.row(F(f, 0)).transpose(), q = V.row(F(f, 1)).transpose(),
                          r = V.row(F(f, 2)).transpose();
    Eigen::Matrix3d Dm;
    Dm << p - mean, q - mean, r - mean;
    const double v = std::abs(Dm.determinant()) / 6.0;
    mp.volume += v;
    const Eigen::Vector3d mid = (mean + p + q + r) / 4.0;
    const Eigen::Vector3d off = mid - mean;
    const double w = density * v / 4.0;
    for (const Eigen::Vector3d& corner : {p, q, r, mean}) {
      const Eigen::Vector3d d = alpha * (corner - mid) + off;
      mp.inertia += w * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
  }
  double vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - about, b = V.row(F(f, 1)).transpose() - about,
                          c = V.row(F(f, 2)).transpose() - about;
    const double s = a.cross(b).dot(c) / 6.0;
    vol += s;
    first += s * (a + b + c) / 4.0;
  }
  mp.com = vol == 0 ? Eigen::Vector3d(V.colwise().mean().transpose()) : Eigen::Vector3d(about + first / vol);
  mp.mass = density * mp.volume;
  return mp;
}

TEST(Atlas3dMassProperties, PairedLoopsAreTheFaceByFaceSumsBitForBit) {
  // Odd and even face counts, jittered vertices, an origin off the mesh.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  for (Mesh m : {test::sphere(0.5, 3), test::cone(0.3, 0.8, 63), test::box(0.2, 0.3, 0.9)}) {
    for (Eigen::Index i = 0; i < m.V.size(); ++i) m.V.data()[i] += jitter(rng);
    for (const Eigen::Index faces : {m.F.rows(), m.F.rows() - 1}) {
      const Eigen::MatrixX3i F = m.F.topRows(faces);
      const Eigen::Vector3d about(0.01, -0.02, 0.3);
      const MassProperties got = atlas3d_mass_properties(m.V, F, kRho, about);
      const MassProperties want = atlas3d_face_by_face(m.V, F, kRho, about);
      EXPECT_EQ(got.volume, want.volume) << faces << " faces";
      EXPECT_EQ(got.mass, want.mass);
      EXPECT_TRUE((got.inertia.array() == want.inertia.array()).all()) << got.inertia << "\n" << want.inertia;
      EXPECT_TRUE((got.com.array() == want.com.array()).all()) << got.com.transpose() << " vs " << want.com.transpose();
      EXPECT_TRUE((signed_volume_centroid(m.V, F, about).array() == want.com.array()).all());
    }
  }
}

}  // namespace
}  // namespace atlas
