// Torque-free rotation: world angular momentum is conserved (first-order drift in dt), and a spin
// about the middle principal axis is unstable (the tennis-racket flip).
#include <cmath>

#include <gtest/gtest.h>

#include "engine/sim/step.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

// An asymmetric free body high above the ground, without angular damping.
SimModel<double> free_body() {
  Mesh box = test::box(0.1, 0.2, 0.4);
  box.V.col(2).array() += 1000.0;
  SimModel<double> m = test::model_of(box, "exact");
  m.angular_damping = 0;
  return m;
}

Eigen::Vector3d angular_momentum(const SimModel<double>& m, const SimState<double>& s) {
  const Eigen::Matrix3d R = s.q.toRotationMatrix();
  return R * m.inertia_body * R.transpose() * s.w;
}

double momentum_drift(double dt) {
  const SimModel<double> m = free_body();
  SimState<double> s = rest_state(m);
  s.w = Eigen::Vector3d(0.8, -0.5, 1.2);
  const Eigen::Vector3d L0 = angular_momentum(m, s);
  double worst = 0;
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int n = 0; n < steps; ++n) {
    s = step(m, s, dt);
    worst = std::max(worst, (angular_momentum(m, s) - L0).norm() / L0.norm());
  }
  return worst;
}

TEST(RigidRotation, AngularMomentumConservedWithFirstOrderDrift) {
  const double d1 = momentum_drift(1e-3);
  const double d2 = momentum_drift(5e-4);
  EXPECT_LT(d1, 1e-3);
  EXPECT_GT(d1, 0);
  EXPECT_NEAR(d2 / d1, 0.5, 0.1);  // first-order method: halving dt halves the drift
}

TEST(RigidRotation, TennisRacketFlipAboutMiddleAxis) {
  const SimModel<double> m = free_body();
  // Box 0.1 x 0.2 x 0.4: principal moments Ixx > Iyy > Izz, so y is the middle axis.
  ASSERT_GT(m.inertia_body(0, 0), m.inertia_body(1, 1));
  ASSERT_GT(m.inertia_body(1, 1), m.inertia_body(2, 2));
  auto min_alignment = [&](const Eigen::Vector3d& axis, const Eigen::Vector3d& w0) {
    SimState<double> s = rest_state(m);
    s.w = w0;
    double lowest = 1;
    for (int n = 0; n < 5000; ++n) {
      s = step(m, s, 1e-3);
      lowest = std::min(lowest, (s.q * axis).dot(axis));
    }
    return lowest;
  };
  // Middle axis: a 1e-3 rad/s wobble grows until the body axis turns over.
  EXPECT_LT(min_alignment(Eigen::Vector3d::UnitY(), Eigen::Vector3d(1e-3, 6.0, 1e-3)), -0.9);
  // Largest and smallest axes: the same wobble stays small.
  EXPECT_GT(min_alignment(Eigen::Vector3d::UnitX(), Eigen::Vector3d(6.0, 1e-3, 1e-3)), 0.99);
  EXPECT_GT(min_alignment(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1e-3, 1e-3, 6.0)), 0.99);
}

}  // namespace
}  // namespace atlas
