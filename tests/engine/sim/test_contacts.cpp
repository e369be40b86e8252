// The contact law on the plane: resting penetration from the spring law, hull-only contact
// candidates giving exactly the all-vertex trajectory, and the fallback past the band being the
// all-vertex run.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/mesh_error.h"
#include "engine/sim/placed_body.h"
#include "engine/sim/platform.h"
#include "engine/sim/step.h"
#include "tests/support/sim_fixture.h"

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
  // A soft contact where the body sinks deeper than its band must be redone with all vertices, and
  // the redone run is the all-vertex run: step_loop_with_fallback restarts the recorder and steps
  // from the same start state on the same all-vertex model, so the two agree bitwise. A box
  // whose bottom has a 10 mm dent: its 9 inner bottom vertices lie 10 mm inside the hull, beyond
  // the 8.7 mm band, so the hull set leaves them out; sunk past 10 mm they touch, and the hull-only
  // run (16 bottom springs) differs from the all-vertex one (25).
  Mesh box = test::box(0.5, 0.5, 0.5, Eigen::Vector3d::Zero(), 4);
  int dented = 0;
  for (Eigen::Index i = 0; i < box.V.rows(); ++i)
    if (box.V(i, 2) == -0.25 && std::abs(box.V(i, 0)) < 0.2 && std::abs(box.V(i, 1)) < 0.2) {
      box.V(i, 2) += 0.01;
      ++dented;
    }
  ASSERT_EQ(dented, 9);
  box = test::placed(box);
  PhysicsProfile soft = physics_profile("atlas3d");
  soft.material.ke = 2e3;  // ~125 kg, settled: 16 springs alone would sink ~38 mm, all 25 ~28 mm
  const MassProperties mp = mass_properties(box, soft.mass, soft.density);
  const SimSettings settings{1e-3, 1.0, 0.02};
  const BodyRun r = simulate_body(box, mp, soft, ground_plane(), ContactSet::kHull, settings);
  const BodyRun all = simulate_body(box, mp, soft, ground_plane(), ContactSet::kAll, settings);
  EXPECT_TRUE(r.hull_fallback);
  EXPECT_EQ(r.model.contacts, "all");
  EXPECT_FALSE(all.hull_fallback);
  EXPECT_EQ(r.model.contact_points.cols(), all.model.contact_points.cols());
  const Trajectory& a = r.trajectory;
  const Trajectory& b = all.trajectory;
  ASSERT_EQ(a.states.size(), b.states.size());  // the hull run's samples were dropped, not kept in front
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.max_depth, b.max_depth);
  EXPECT_EQ(a.max_active, b.max_active);
  for (size_t k = 0; k < a.states.size(); ++k) {
    ASSERT_EQ(a.states[k].x_com, b.states[k].x_com) << "sample " << k;
    ASSERT_EQ(a.states[k].q.coeffs(), b.states[k].q.coeffs()) << "sample " << k;
    ASSERT_EQ(a.states[k].v, b.states[k].v) << "sample " << k;
    ASSERT_EQ(a.states[k].w, b.states[k].w) << "sample " << k;
  }
  // What was abandoned: the hull-only run from the same start sinks past the band, touches with
  // 16 vertices, and ends lower than the all-vertex run (8 mm after 1 s; 10 mm once settled).
  const PlacedBody hull_only(box, mp, soft, ground_plane(), ContactSet::kHull);
  ASSERT_EQ(hull_only.first().contacts, "hull");
  const Trajectory h = simulate(hull_only.first(), hull_only.start(0, 0), settings);
  std::printf("dented box, ke 2e3: hull-only %ld candidates sink %.4f m (band %.4f m); all %ld sink %.4f m\n",
              long(hull_only.first().contact_points.cols()), h.max_depth, hull_only.band(),
              long(all.model.contact_points.cols()), b.max_depth);
  EXPECT_GE(h.max_depth, hull_only.band());
  EXPECT_EQ(h.max_active, 16);
  EXPECT_EQ(b.max_active, 25);
  EXPECT_GT(b.states.back().x_com.z() - h.states.back().x_com.z(), 0.005);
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
  const SimModel<double> models[] = {test::model_of(torus, "atlas3d", ContactSet::kHull),
                                     build_sim_model(cube, mass_properties(cube, p.mass, p.density), p, ball,
                                                     ContactSet::kAll, default_hull_band(cube))};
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

TEST(BodyModel, AnIndefiniteInertiaIsRefusedWithItsMoments) {
  // What profile exact can make of an open surface with many small holes: caps whose solid has a
  // negative principal moment. No body has one, and stepping it would only blow up later.
  const Mesh box = test::placed(test::box(0.4, 0.4, 0.8));
  const PhysicsProfile p = physics_profile("exact");
  MassProperties mp = mass_properties(box, p.mass, p.density);
  EXPECT_NO_THROW(build_sim_model(box, mp, p, ground_plane(), ContactSet::kAll, default_hull_band(box)));
  mp.inertia = Eigen::Vector3d(-2.0, 5.0, 6.0).asDiagonal();
  mp.capped_loops = 12;
  try {
    build_sim_model(box, mp, p, ground_plane(), ContactSet::kAll, default_hull_band(box));
    FAIL() << "an indefinite inertia tensor was accepted";
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not positive definite"), std::string::npos) << what;
    EXPECT_NE(what.find("-2"), std::string::npos) << what;
    EXPECT_NE(what.find("12 boundary loops"), std::string::npos) << what;
  }
  mp.capped_loops = 0;  // a closed mesh: no word of caps
  try {
    build_sim_model(box, mp, p, ground_plane(), ContactSet::kAll, default_hull_band(box));
    FAIL() << "an indefinite inertia tensor was accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()).find("boundary loops"), std::string::npos) << e.what();
  }
}

TEST(BodyModel, ATriangleSoupUnderProfileExactIsRefusedNotSteppedForHours) {
  // A box whose triangles share no vertices (as an STL's are before welding): profile exact caps
  // each triangle's own loop, which encloses no volume, so the body weighs almost nothing and its
  // stable step is near zero. It is refused at once with what it encloses; welded, it is a box.
  const Mesh box = test::placed(test::box(0.4, 0.4, 0.8));
  Mesh soup = box;
  soup.V.resize(3 * box.F.rows(), 3);
  for (Eigen::Index f = 0; f < box.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = box.V.row(box.F(f, k));
      soup.F(f, k) = static_cast<int>(3 * f + k);
    }
  const PhysicsProfile p = physics_profile("exact");
  const MassProperties mp = mass_properties(soup, p.mass, p.density);
  EXPECT_LT(mp.volume, 1e-9 * 0.4 * 0.4 * 0.8);
  try {
    build_sim_model(soup, mp, p, ground_plane(), ContactSet::kAll, default_hull_band(soup));
    FAIL() << "a solid of volume " << mp.volume << " m^3 was accepted";
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("of its bounding box: that is no solid"), std::string::npos) << what;
    EXPECT_NE(what.find("12 boundary loops"), std::string::npos) << what;
  }
  const MassProperties welded = mass_properties(box, p.mass, p.density);
  EXPECT_NEAR(welded.volume, 0.4 * 0.4 * 0.8, 1e-12);
  EXPECT_NO_THROW(build_sim_model(box, welded, p, ground_plane(), ContactSet::kAll, default_hull_band(box)));
}

}  // namespace
}  // namespace atlas
