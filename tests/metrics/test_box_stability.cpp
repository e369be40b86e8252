// Physical ground truth for the metrics: a box stands with margin atan(w/h); tipped past it, it
// falls onto its side; a cone on its apex falls.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/sim/placed_body.h"
#include "engine/sim/tilt.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

struct Outcome {
  double trd;
  double own_axis_tilt_deg;  // how far the solid's own up axis ends from world z
};

Outcome simulate_tipped(const Mesh& upright, double tilt_rad, ContactSet contacts = ContactSet::kAuto) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Mesh m = test::placed(test::rotated(upright, R));
  const PhysicsProfile p = physics_profile("atlas3d");
  const BodyRun run =
      simulate_body(m, mass_properties(m, p.mass, p.density), p, ground_plane(), contacts, SimSettings{});
  const Eigen::Vector3d own_up = run.trajectory.states.back().q * (R * Eigen::Vector3d::UnitZ());
  return {trd(run.trajectory), std::acos(std::clamp(own_up.z(), -1.0, 1.0)) * 180 / M_PI};
}

TEST(BoxStability, UprightBoxStandsWithMarginAtanWOverH) {
  for (const auto& [w, h] : {std::pair{0.4, 0.8}, std::pair{0.3, 0.3}, std::pair{0.2, 1.0}}) {
    const Mesh box = test::placed(test::box(w, w, h));
    const MassProperties mp = exact_mass_properties(box.V, box.F, 1000);
    const StaticStability st = static_stability(box.V, mp.com, 1e-6);
    EXPECT_TRUE(st.standable);
    EXPECT_NEAR(st.margin_rad, std::atan(w / h), 1e-9);
    EXPECT_EQ(st.support_polygon.size(), 4u);
    EXPECT_LT(simulate_tipped(test::box(w, w, h), 0.0).trd, 1e-4) << w << " x " << h;
  }
}

TEST(BoxStability, BoxTippedPastItsMarginFallsOnItsSide) {
  const double w = 0.4, h = 0.8;
  const Outcome o = simulate_tipped(test::box(w, w, h), std::atan(w / h) + 0.15);
  EXPECT_GT(o.trd, 0.5);
  EXPECT_NEAR(o.own_axis_tilt_deg, 90.0, 3.0);
  // Just inside the margin it rocks back upright.
  const Outcome back = simulate_tipped(test::box(w, w, h), std::atan(w / h) - 0.1);
  EXPECT_LT(back.own_axis_tilt_deg, 1.0);
}

TEST(BoxStability, TippedBoxStaticVerdictIsNegative) {
  const double w = 0.4, h = 0.8, tilt = std::atan(w / h) + 0.15;
  const Mesh m = test::placed(
      test::rotated(test::box(w, w, h), Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix()));
  const StaticStability st = static_stability(m.V, exact_mass_properties(m.V, m.F, 1000).com, 1e-6);
  EXPECT_FALSE(st.standable);
  EXPECT_LT(st.margin_rad, 0);
}

TEST(BoxStability, ConeOnItsApexFalls) {
  const Mesh cone = test::cone(0.3, 0.8, 64);
  const Outcome o = simulate_tipped(cone, 0.02);
  EXPECT_GT(o.trd, 0.3);
  EXPECT_GT(o.own_axis_tilt_deg, 45.0);
  const Mesh placed = test::placed(cone);
  const StaticStability st = static_stability(placed.V, exact_mass_properties(placed.V, placed.F, 1000).com, 1e-6);
  EXPECT_FALSE(st.standable);
}

}  // namespace
}  // namespace atlas
