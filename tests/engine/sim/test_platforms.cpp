// The incline and the sphere against closed-form mechanics: static friction holds a box on a
// 10 degree slope, Coulomb sliding has acceleration g (sin θ - μ cos θ), a ball rolls with
// 5/7 g sin θ, and a cube on a sphere is stable when its centre of mass lies below the sphere's
// radius above the contact (h < R): far from the boundary with the profile's friction, and near it
// as rigid rolling predicts once the friction does not creep.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/sim/place_on_platform.h"
#include "engine/sim/step.h"
#include "engine/sim/tilt.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

constexpr double kG = 9.81;

struct PlatformRun {
  SimModel<double> model;
  Trajectory trajectory;
};

// `upright` (z up) stood on `platform` with the named profile and friction, simulated for T s.
PlatformRun run_on(const Mesh& upright, const Platform& platform, double mu, double T,
                   const std::string& profile_name = "exact") {
  PhysicsProfile p = physics_profile(profile_name);
  p.material.mu = mu;
  const Mesh on = place_on_platform(upright, mass_properties(upright, p.mass, p.density).com, platform);
  const SimModel<double> m = build_sim_model(on, mass_properties(on, p.mass, p.density), p, platform, ContactSet::kAuto,
                                             default_hull_band(on));
  return {m, simulate(m, rest_state(m), SimSettings{1e-3, T, 0.02})};
}

// Distance travelled along the incline's downhill direction, from the first sample.
double downhill(const Platform& incline, const Trajectory& t, size_t k) {
  const Eigen::Vector3d g(0, 0, -1);
  const Eigen::Vector3d d = (g - g.dot(incline.normal) * incline.normal).normalized();
  return (t.states[k].x_com - t.states[0].x_com).dot(d);
}

// Downhill acceleration from a least-squares parabola through the samples in [t0, t1].
double fitted_acceleration(const Platform& incline, const Trajectory& t, double t0, double t1) {
  Eigen::MatrixXd A(0, 3);
  Eigen::VectorXd b(0);
  for (size_t k = 0; k < t.t.size(); ++k) {
    if (t.t[k] < t0 - 1e-9 || t.t[k] > t1 + 1e-9) continue;
    A.conservativeResize(A.rows() + 1, 3);
    b.conservativeResize(b.size() + 1);
    A.row(A.rows() - 1) << 1.0, t.t[k], t.t[k] * t.t[k];
    b(b.size() - 1) = downhill(incline, t, k);
  }
  return 2.0 * A.colPivHouseholderQr().solve(b)(2);
}

TEST(Platforms, ParsesPlaneInclineAndSphere) {
  EXPECT_EQ(parse_platform("plane").normal, Eigen::Vector3d::UnitZ());
  const Platform i = parse_platform("incline:10");
  EXPECT_NEAR(std::acos(i.normal.z()) * 180 / M_PI, 10.0, 1e-12);
  EXPECT_TRUE(i.hull_contacts_suffice());
  const Platform s = parse_platform("sphere:0.5");
  EXPECT_FALSE(s.hull_contacts_suffice());
  EXPECT_NEAR(s.signed_distance(Eigen::Vector3d(0, 0, 0.1)), 0.1, 1e-15);
  EXPECT_THROW(parse_platform("incline:abc"), std::invalid_argument);
  EXPECT_THROW(parse_platform("incline:95"), std::invalid_argument);
  EXPECT_THROW(parse_platform("sphere:-1"), std::invalid_argument);
  EXPECT_THROW(parse_platform("table"), std::invalid_argument);
}

TEST(Platforms, PlacementTouchesTheSurfaceAtTheLowestPoint) {
  const Mesh box = test::placed(test::box(0.1, 0.1, 0.1, Eigen::Vector3d::Zero(), 4));
  for (const Platform& p : {incline(10), sphere_platform(0.3), sphere_platform(0.02)}) {
    const Mesh on = place_on_platform(box, exact_mass_properties(box.V, box.F, 1000).com, p);
    double lowest = 1e9;
    for (Eigen::Index i = 0; i < on.V.rows(); ++i)
      lowest = std::min(lowest, p.signed_distance(Eigen::Vector3d(on.V.row(i).transpose())));
    EXPECT_NEAR(lowest, 0.0, 1e-12) << p.name;
  }
}

TEST(Platforms, BoxHeldByFrictionOnTenDegreeIncline) {
  // tan 10° ≈ 0.18 < μ = 0.5: no sliding. Warp's friction is viscous below the Coulomb cap, so the
  // box creeps at the constant speed where the four corners' kf v balance m g sin θ (27 kg: 1.2 cm/s).
  // (The bodies here weigh tens of kg: Warp's explicit damping is unstable for kd n dt / m > 2.)
  const Platform slope = incline(10);
  const PlatformRun r = run_on(test::placed(test::box(0.3, 0.3, 0.3)), slope, 0.5, 2.0);
  const double theta = 10 * M_PI / 180;
  const double creep = r.model.mass * kG * std::sin(theta) / (4 * r.model.material.kf);
  const Trajectory& t = r.trajectory;
  const double v = (downhill(slope, t, 100) - downhill(slope, t, 50)) / 1.0;
  std::printf("incline 10 deg, mu 0.5: creep %.5f m/s (viscous prediction %.5f)\n", v, creep);
  EXPECT_NEAR(v, creep, 0.02 * creep);
  EXPECT_LT(downhill(slope, t, 100), 0.03);                         // under 3 cm in 2 s
  EXPECT_NEAR(fitted_acceleration(slope, t, 0.5, 2.0), 0.0, 1e-3);  // it does not speed up
  EXPECT_LT(tilt_deg(t.states.front().q, t.states.back().q), 0.1);
}

TEST(Platforms, BoxSlidesWithCoulombAccelerationAtLowFriction) {
  // μ = 0.1 < tan 10°: steady sliding at a = g (sin θ - μ cos θ) once kf |v_t| exceeds the cap.
  const Platform slope = incline(10);
  const double mu = 0.1, theta = 10 * M_PI / 180;
  const PlatformRun r = run_on(test::placed(test::box(0.3, 0.3, 0.3)), slope, mu, 2.0);
  const double a = fitted_acceleration(slope, r.trajectory, 0.5, 2.0);
  std::printf("incline 10 deg, mu 0.1: a = %.5f m/s^2 (g (sin - mu cos) = %.5f)\n", a,
              kG * (std::sin(theta) - mu * std::cos(theta)));
  EXPECT_NEAR(a, kG * (std::sin(theta) - mu * std::cos(theta)), 1e-3 * kG);
  EXPECT_LT(tilt_deg(r.trajectory.states.front().q, r.trajectory.states.back().q), 0.5);  // slides, no tumble
}

TEST(Platforms, BallRollsDownTheIncline) {
  // A solid ball rolling without slipping accelerates at 5/7 g sin θ (sliding would give g sin θ)
  // and turns at v / r about the axis across the slope. The contact damping kd max(-v_n, 0) acts
  // only on vertices entering contact, which is a rolling resistance: the ball comes out a few
  // per cent slower (12 % on this 10k-vertex ball, less on finer ones), never faster.
  const Platform slope = incline(10);
  const double theta = 10 * M_PI / 180, radius = 0.2;
  const double rolling = 5.0 / 7.0 * kG * std::sin(theta);
  const PlatformRun r = run_on(test::placed(test::sphere(radius, 5)), slope, 0.5, 2.0);
  const Trajectory& t = r.trajectory;
  const double a = fitted_acceleration(slope, t, 0.5, 2.0);
  std::printf("ball on incline 10 deg: a = %.4f m/s^2 = %.3f x 5/7 g sin\n", a, a / rolling);
  EXPECT_GT(a, 0.85 * rolling);
  EXPECT_LT(a, 1.0 * rolling);
  const Eigen::Vector3d down = (Eigen::Vector3d(0, 0, -1) + std::cos(theta) * slope.normal).normalized();
  const double v = t.states.back().v.dot(down);
  const double spin = t.states.back().w.dot(slope.normal.cross(down));
  EXPECT_GT(v, 0.85 * rolling * 2.0);       // it got going: 5/7 g sin θ · 2 s = 2.4 m/s
  EXPECT_NEAR(spin * radius, v, 0.02 * v);  // rolling, not sliding
}

// A 30 cm cube flat on top of a sphere of radius R, its centre of mass s0 = 2 mm off the top: it is
// h = 15 cm above the contact, so it rocks back when R > h and rolls off when R < h. The faces are
// gridded (n x n) because contacts are vertices: a sphere smaller than the face must meet a vertex.
struct CubeOnSphere {
  double worst_deg = 0;  ///< largest tilt from the start
  double worst_t = 0;    ///< when, s
  double final_deg = 0;  ///< tilt at T
};
CubeOnSphere cube_on_sphere(double R, int n = 20, double kf = -1, double dt = 1e-3, double T = 2.0) {
  const Mesh cube = test::placed(test::box(0.3, 0.3, 0.3, Eigen::Vector3d::Zero(), n));
  PhysicsProfile p = physics_profile("exact");
  if (kf > 0) p.material.kf = kf;
  Platform sphere = sphere_platform(R);
  const Mesh on = place_on_platform(cube, mass_properties(cube, p.mass, p.density).com, sphere);
  sphere.point.x() -= 2e-3;  // the face is flat, so the moved sphere still touches it
  const SimModel<double> m =
      build_sim_model(on, mass_properties(on, p.mass, p.density), p, sphere, ContactSet::kAuto, default_hull_band(on));
  EXPECT_EQ(m.contacts, "all") << "the hull shortcut is not exact on a sphere";
  const Trajectory t = simulate(m, rest_state(m), SimSettings{dt, T, 0.02});
  CubeOnSphere out;
  for (size_t k = 0; k < t.states.size(); ++k) {
    const double tilt = tilt_deg(t.states[0].q, t.states[k].q);
    if (tilt > out.worst_deg) {
      out.worst_deg = tilt;
      out.worst_t = t.t[k];
    }
  }
  out.final_deg = tilt_deg(t.states[0].q, t.states.back().q);
  std::printf(
      "cube (h = 0.15 m, %dx%d grid) on sphere R = %.3f m (h/R %.3f), kf %g, dt %g: largest tilt %.2f deg at %.2f s, "
      "%.2f deg at %.1f s\n",
      n, n, R, 0.15 / R, p.material.kf, dt, out.worst_deg, out.worst_t, out.final_deg, T);
  return out;
}

double cube_on_sphere_worst_tilt(double R) { return cube_on_sphere(R).worst_deg; }

TEST(Platforms, CubeStaysOnALargeSphere) {
  EXPECT_LT(cube_on_sphere_worst_tilt(2.0), 10.0);
  EXPECT_LT(cube_on_sphere_worst_tilt(0.4), 10.0);
}

TEST(Platforms, CubeFallsOffASmallSphere) {
  EXPECT_GT(cube_on_sphere_worst_tilt(0.1), 30.0);
  EXPECT_GT(cube_on_sphere_worst_tilt(0.05), 30.0);
}

// Rolling without slipping from rest, a flat face on a sphere: after turning by a the centre of
// mass is at height (R + h) cos a + (R a - s0) sin a above the sphere's centre (the contact has
// moved R a along the face). Energy is only lost, so the cube turns back no later than where that
// height returns to its start, R + h: the first a > 0 at which it does, in degrees, or -1 when it
// never does before 90 degrees (it rolls off). Small a: a = 2 s0 / (R - h), so none for R <= h; for
// s0 = 2 mm the last R with a turning point is 0.1642 (turning at 24 degrees).
double rolling_turn_deg(double R, double h = 0.15, double s0 = 2e-3) {
  for (double a = 1e-5; a < M_PI / 2; a += 1e-5)
    if ((R + h) * std::cos(a) + (R * a - s0) * std::sin(a) >= R + h) return a * 180 / M_PI;
  return -1;
}

TEST(Platforms, CubeOnASphereNearTheBoundaryRocksAsRollingPredicts) {
  // Near h = R the restoring offset at the turn is only 2 s0 = 4 mm, so two things the far tests
  // can ignore decide the outcome: the face's vertex spacing (a 60 x 60 grid: 5 mm) and the
  // viscous friction, under which a held body creeps (docs/protocol.md §2.7: no static friction).
  // With kf 2e4 the creep is 20 times slower and the contact rolls (dt 1e-4 keeps kf n dt / m = 1.6
  // < 2 for the 27 kg cube on its ~21 touching vertices); then the largest tilt is the rolling
  // model's turning angle, less what damping takes (5-6 % here), and the cube turns back.
  const int n = 60;
  const double kf = 2e4, dt = 1e-4, T = 3.0;
  for (const double R : {0.2, 0.18, 0.17}) {  // h/R 0.75, 0.83, 0.88
    const double turn = rolling_turn_deg(R);
    ASSERT_GT(turn, 0);
    const CubeOnSphere c = cube_on_sphere(R, n, kf, dt, T);
    std::printf("  rolling model: turns back at %.2f deg\n", turn);
    EXPECT_LT(c.worst_deg, 1.02 * turn) << "R " << R;
    EXPECT_GT(c.worst_deg, 0.85 * turn) << "R " << R;
    EXPECT_LT(c.final_deg, 0.9 * c.worst_deg) << "R " << R << ": it turned back";
  }
  // Just past the model's boundary for this offset (R 0.16 < 0.1642, though still h < R), and just
  // past h = R: no turning point, it rolls off.
  for (const double R : {0.16, 0.145}) {  // h/R 0.94, 1.03
    EXPECT_LT(rolling_turn_deg(R), 0);
    EXPECT_GT(cube_on_sphere(R, n, kf, dt, T).worst_deg, 30.0) << "R " << R;
  }
  // With the profile's kf 1e3 the same cube creeps: at h/R 0.83 it is past the rolling model's
  // turn within 2 s and still going (that is why the far tests keep away from the boundary).
  const CubeOnSphere creeping = cube_on_sphere(0.18, n, -1, dt, 2.0);
  EXPECT_GT(creeping.worst_deg, 1.2 * rolling_turn_deg(0.18));
  EXPECT_NEAR(creeping.worst_t, 2.0, 1e-9);  // the largest tilt is the last
}

}  // namespace
}  // namespace atlas
