// The hand-written pullbacks of one step's pieces against forward-mode Jets through the engine's
// own templates (contact_force, integrate_angular, toRotationMatrix): for seeded random inputs,
// in the law's sticking and sliding regimes, approaching and separating, and through the inertia.
#include <random>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "engine/sim/contact_forces.h"
#include "engine/sim/step.h"
#include "methods/atlas3d/step_vjp.h"

namespace atlas {
namespace {

std::mt19937_64 rng(11);
double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
Eigen::Vector3d random_vector(double scale) {
  return Eigen::Vector3d(uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale));
}
Eigen::Vector4d random_vector4() {
  return Eigen::Vector4d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
}

// Both sides' relative agreement: |a - b| <= tol (1 + |b|) entry by entry.
void expect_close(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol, const char* what) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  const double scale = 1.0 + b.cwiseAbs().maxCoeff();
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol * scale) << what << "\nhand:\n" << a << "\njets:\n" << b;
}

TEST(StepVjp, RotationMatchesJets) {
  using J = ceres::Jet<double, 4>;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector4d c = random_vector4();  // not unit
    Eigen::Matrix3d G;
    for (int i = 0; i < 9; ++i) G.data()[i] = uniform(-1, 1);
    Eigen::Quaternion<J> qj;
    for (int i = 0; i < 4; ++i) qj.coeffs()[i] = J(c[i], i);
    const Eigen::Matrix<J, 3, 3> R = qj.toRotationMatrix();
    Eigen::Vector4d expected = Eigen::Vector4d::Zero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) expected += G(a, b) * R(a, b).v;
    expect_close(rotation_vjp(Eigen::Quaterniond(c), G), expected, 1e-13, "rotation");
  }
}

TEST(StepVjp, ContactLawMatchesJetsWhenStickingAndSliding) {
  using J = ceres::Jet<double, 7>;
  const ContactMaterial mat;  // ke 1e5, kd 1e3, kf 1e3, mu 0.5
  int sticking = 0, sliding = 0, separating = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d n = random_vector(1).normalized();
    const double d = -uniform(1e-6, 2e-3);
    // Tangential speeds from 1e-5 to 1 m/s: kf |vt| against mu (ke |d| ...) puts both regimes in.
    const Eigen::Vector3d vel = random_vector(std::pow(10.0, uniform(-5, 0)));
    const Eigen::Vector3d g_f = random_vector(1);
    Eigen::Matrix<J, 3, 1> velj, nj;
    for (int i = 0; i < 3; ++i) {
      velj[i] = J(vel[i], i);
      nj[i] = J(n[i], 3 + i);
    }
    const Eigen::Matrix<J, 3, 1> f = contact_force<J>(mat, velj, nj, J(d, 6));
    Eigen::Matrix<double, 7, 1> expected = Eigen::Matrix<double, 7, 1>::Zero();
    for (int i = 0; i < 3; ++i) expected += g_f[i] * f[i].v;
    const ContactLawVjp got = contact_law_vjp(mat, vel, n, d, g_f);
    Eigen::Matrix<double, 7, 1> hand;
    hand << got.g_vel, got.g_n, got.g_d;
    expect_close(hand, expected, 1e-11, "contact law");
    // The force is contact_force's in doubles; the Jets' value part rounds its divisions otherwise.
    expect_close(got.f, Eigen::Vector3d(f[0].a, f[1].a, f[2].a), 1e-14, "contact force");
    const double vn = vel.dot(n), normal = mat.ke * (-d) + (vn < 0 ? -mat.kd * vn : 0.0);
    const double vt = (vel - vn * n).norm();
    (mat.kf * vt < mat.mu * normal ? sticking : sliding) += 1;
    separating += vn > 0;
  }
  EXPECT_GT(sticking, 20);
  EXPECT_GT(sliding, 20);
  EXPECT_GT(separating, 20);
}

TEST(StepVjp, AngularHalfMatchesJetsWithAndWithoutTheInertia) {
  using J = ceres::Jet<double, 19>;
  for (int trial = 0; trial < 20; ++trial) {
    const bool through_inertia = trial % 2 == 1;
    // A positive definite inertia with a general orientation, a unit quaternion, a spin and a torque.
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i) A.data()[i] = uniform(-1, 1);
    const Eigen::Matrix3d I = A * A.transpose() + 0.2 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d I_inv = I.inverse();
    const Eigen::Quaterniond q = Eigen::Quaterniond(random_vector4()).normalized();
    const Eigen::Vector3d w = random_vector(3), torque = random_vector(5);
    const double dt = 1e-3, damping = 0.05;
    const Eigen::Vector4d g_q1 = random_vector4();
    const Eigen::Vector3d g_w1 = random_vector(1);
    Eigen::Quaternion<J> qj;
    Eigen::Matrix<J, 3, 1> wj, tj;
    for (int i = 0; i < 4; ++i) qj.coeffs()[i] = J(q.coeffs()[i], i);
    for (int i = 0; i < 3; ++i) {
      wj[i] = J(w[i], 4 + i);
      tj[i] = J(torque[i], 7 + i);
    }
    Eigen::Matrix<J, 3, 3> Ij;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Ij(r, c) = through_inertia ? J(I(r, c), 10 + 3 * r + c) : J(I(r, c));
    const Eigen::Matrix<J, 3, 3> Ij_inv =
        through_inertia ? Eigen::Matrix<J, 3, 3>(Ij.inverse()) : Eigen::Matrix<J, 3, 3>(I_inv.cast<J>());
    integrate_angular<J, J>(Ij, Ij_inv, damping, tj, dt, qj, wj);
    Eigen::Matrix<double, 19, 1> expected = Eigen::Matrix<double, 19, 1>::Zero();
    for (int i = 0; i < 4; ++i) expected += g_q1[i] * qj.coeffs()[i].v;
    for (int i = 0; i < 3; ++i) expected += g_w1[i] * wj[i].v;
    const AngularVjp got = angular_step_vjp(I, I_inv, damping, torque, dt, q, w, g_q1, g_w1, through_inertia);
    const Eigen::Vector4d g_q = got.g_q + rotation_vjp(q, got.g_R);
    expect_close(g_q, expected.head<4>(), 1e-12, "quaternion");
    expect_close(got.g_w, expected.segment<3>(4), 1e-12, "angular velocity");
    expect_close(got.g_torque, expected.segment<3>(7), 1e-12, "torque");
    Eigen::Matrix3d g_I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) g_I(r, c) = expected[10 + 3 * r + c];
    expect_close(got.g_inertia, g_I, 1e-11, through_inertia ? "inertia" : "inertia (held: zero)");
  }
}

}  // namespace
}  // namespace atlas
