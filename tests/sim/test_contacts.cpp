// The contact law on the plane: resting penetration from the spring law, and hull-only contact
// candidates giving exactly the all-vertex trajectory.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "sim/sim_fixture.h"
#include "sim/platform.h"
#include "sim/placed_body.h"
#include "sim/step.h"

namespace atlas {
namespace {

TEST(Contacts, RestingBoxSinksByWeightOverStiffness) {
  // Box with 4 bottom corners; at rest each carries m g / 4 on a spring ke: depth m g / (4 ke).
  const Mesh box = test::placed(test::box(0.4, 0.4, 0.8));
  const SimModel<double> m = test::model_of(box);
  SimState<double> s = rest_state(m);
  for (int n = 0; n < 3000; ++n) s = step(m, s, 1e-3);
  const double depth = m.mass * 9.81 / (4 * m.material.ke);
  // The contact point sits a thickness inside the surface, so the box floats that much higher.
  EXPECT_NEAR(s.x_com.z() - m.com_body.z(), -depth + m.thickness, 1e-6);
  EXPECT_LT(s.v.norm(), 1e-6);
}

Trajectory run(const Mesh& mesh, ContactSet set, int* candidates) {
  const SimModel<double> m = test::model_of(mesh, "atlas3d", set);
  *candidates = static_cast<int>(m.contact_points.cols());
  return simulate(m, rest_state(m), SimSettings{});
}

TEST(Contacts, HullCandidatesGiveTheAllVertexTrajectory) {
  // A torus on its rim, tipped so it falls and rolls: many inner-ring vertices are not on the hull.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(M_PI / 2 - 0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Mesh torus = test::placed(test::rotated(test::torus(0.3, 0.1, 64, 32), tilt));
  int n_all = 0, n_hull = 0;
  const Trajectory all = run(torus, ContactSet::kAll, &n_all);
  const Trajectory hull = run(torus, ContactSet::kHull, &n_hull);
  EXPECT_LT(n_hull, n_all);
  ASSERT_EQ(all.states.size(), hull.states.size());
  double moved = 0;
  for (size_t k = 0; k < all.states.size(); ++k) {
    EXPECT_EQ(all.states[k].x_com, hull.states[k].x_com) << "sample " << k;
    EXPECT_EQ(all.states[k].q.coeffs(), hull.states[k].q.coeffs()) << "sample " << k;
    moved = std::max(moved, (all.states[k].x_com - all.states[0].x_com).norm());
  }
  EXPECT_GT(moved, 0.05);  // it really fell
  // The band holds: nothing sank as deep as a left-out vertex lies inside the hull.
  EXPECT_LT(hull.max_depth, 0.01 * (torus.V.colwise().maxCoeff() - torus.V.colwise().minCoeff()).norm());
}

TEST(Contacts, SimulateBodyFallsBackWhenTheBandIsExceeded) {
  // A soft contact where the box sinks deeper than 1 % of its size must be redone with all vertices.
  const Mesh box = test::placed(test::box(0.5, 0.5, 0.5, Eigen::Vector3d::Zero(), 4));
  PhysicsProfile soft = physics_profile("atlas3d");
  soft.material.ke = 2e3;  // 125 kg on 25 springs sinks ~2.5 cm, past the 8.7 mm band
  const BodyRun r = simulate_body(box, mass_properties(box, soft.mass, soft.density), soft, ground_plane(), ContactSet::kHull,
                                  SimSettings{1e-3, 1.0, 0.02});
  EXPECT_TRUE(r.hull_fallback);
  EXPECT_EQ(r.model.contacts, "all");
}

// Steps `m` from rest for `steps` steps, with or without the clearance memory, and returns the
// states and the number of contacts seen.
std::vector<SimState<double>> stepped(const SimModel<double>& m, int steps, bool remember, long* contacts) {
  std::vector<SimState<double>> out;
  SimState<double> s = rest_state(m);
  ContactScratch scratch;
  *contacts = 0;
  for (int k = 0; k < steps; ++k) {
    const ContactWrench<double> c = contact_forces(m, s, remember ? &scratch : nullptr);
    *contacts += c.active;
    s = integrate(m, s, c, 1e-3);
    out.push_back(s);
  }
  return out;
}

TEST(Contacts, RememberedClearancesChangeNothing) {
  // A tumbling torus on the plane and a box rolling off a small sphere: skipping candidates by
  // their remembered clearance gives bitwise the states of checking every candidate every step.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(M_PI / 2 - 0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Mesh torus = test::placed(test::rotated(test::torus(0.3, 0.1, 64, 32), tilt));
  Mesh cube = test::placed(test::box(0.3, 0.3, 0.3, Eigen::Vector3d::Zero(), 12));
  const PhysicsProfile p = physics_profile("exact");
  Platform ball = sphere_platform(0.1);
  ball.point.x() -= 0.01;
  const SimModel<double> models[] = {
      test::model_of(torus, "atlas3d", ContactSet::kHull),
      build_sim_model(cube, mass_properties(cube, p.mass, p.density), p, ball, ContactSet::kAll, default_hull_band(cube))};
  for (const SimModel<double>& m : models) {
    long touched_with = 0, touched_without = 0;
    const auto with = stepped(m, 1500, true, &touched_with);
    const auto without = stepped(m, 1500, false, &touched_without);
    EXPECT_EQ(touched_with, touched_without);
    EXPECT_GT(touched_with, 1000);
    for (size_t k = 0; k < with.size(); ++k) {
      ASSERT_EQ(with[k].x_com, without[k].x_com) << m.platform.name << " step " << k;
      ASSERT_EQ(with[k].q.coeffs(), without[k].q.coeffs()) << m.platform.name << " step " << k;
    }
    EXPECT_GT((with.back().x_com - with.front().x_com).norm(), 0.02) << m.platform.name << ": it moved";
  }
}

}  // namespace
}  // namespace atlas
