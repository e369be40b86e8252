// A body with no contact follows the integrator's discrete free-fall law exactly.
#include <gtest/gtest.h>

#include "engine/sim/step.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

TEST(FreeFall, MatchesDiscreteClosedForm) {
  Mesh box = test::box(0.2, 0.3, 0.4);
  box.V.col(2).array() += 100.0;  // far above the ground: no contact during the fall
  const SimModel<double> m = test::model_of(box);
  SimState<double> s = rest_state(m);
  const double z0 = s.x_com.z(), dt = 1e-3, g = 9.81;
  for (int n = 1; n <= 2000; ++n) {
    s = step(m, s, dt);
    ASSERT_NEAR(s.x_com.z(), z0 - 0.5 * g * dt * dt * n * (n + 1), 1e-9) << "step " << n;
    ASSERT_NEAR(s.v.z(), -g * dt * n, 1e-9);
  }
  EXPECT_DOUBLE_EQ(s.x_com.x(), m.com_body.x());
  EXPECT_TRUE(s.q.coeffs().isApprox(Eigen::Quaterniond::Identity().coeffs()));
}

}  // namespace
}  // namespace atlas
