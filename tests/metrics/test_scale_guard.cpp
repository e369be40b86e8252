// Bodies too light or too heavy for the authors' absolute contact constants: a light body that the
// explicit penalty contact launches is flagged integration_unstable (no verdict) with the fallback
// off, stands under --dt auto, and under the stable-step fallback is the --dt auto run, recorded as
// such; a heavy one carries the contact-sink warning.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/sim/step_loop.h"
#include "metrics/standard_metrics.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

nlohmann::json trd_of(const Mesh& upright, double dt, bool fallback = false) {
  PhysicsProfile p = physics_profile("atlas3d");
  p.stable_step_fallback = fallback;
  const MassProperties mp = mass_properties(upright, p.mass, p.density);
  SimSettings sim;
  sim.dt = dt;
  const Platform ground = ground_plane();
  return TrdMetric(sim).evaluate(MetricInput{"cube", upright, mp, p, ground, ContactSet::kAuto});
}

TEST(ScaleGuard, SmallCubesAreFlaggedUnderTheAuthorsStepAndStandUnderAuto) {
  for (const double side : {0.1, 0.01}) {
    const Mesh cube = test::placed(test::box(side, side, side));
    try {
      trd_of(cube, 1e-3);
      FAIL() << side << " m cube: no integration_unstable under dt = 1 ms";
    } catch (const IntegrationUnstable& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("integration_unstable"), std::string::npos) << what;
      EXPECT_NE(what.find("--extent 1"), std::string::npos) << what;
      EXPECT_NE(what.find("--dt auto"), std::string::npos) << what;
      EXPECT_NE(what.find("too light for that step"), std::string::npos) << what;           // the likely cause
      EXPECT_NE(what.find("stable for this body up to dt = "), std::string::npos) << what;  // its bound
    }
    const nlohmann::json r = trd_of(cube, 0);  // auto
    EXPECT_LT(r["trd"].get<double>(), 1e-3) << side;
    EXPECT_LT(r["dt"].get<double>(), 1e-3) << side;
    EXPECT_NEAR(std::fmod(0.02 / r["dt"].get<double>(), 1.0), 0.0, 1e-6);  // it divides the sample step
    const double z0 = r["start_com"][2], z1 = r["final_com"][2];
    EXPECT_LT(std::abs(z1 - z0), 0.01 * side) << side << " m cube moved from " << z0 << " to " << z1;
  }
}

TEST(ScaleGuard, TheFallbackRunIsTheAutoRunAndSaysSo) {
  // A 0.1 m cube (1 kg) is unstable at 1 ms; its stable step, 1.25e-4 s or less, is above the
  // smallest the fallback takes: the fallback's record is the --dt auto run's, flagged.
  const Mesh cube = test::placed(test::box(0.1, 0.1, 0.1));
  const nlohmann::json fell_back = trd_of(cube, 1e-3, true), automatic = trd_of(cube, 0, true);
  EXPECT_TRUE(fell_back["authors_dt_unstable"].get<bool>());
  EXPECT_FALSE(automatic["authors_dt_unstable"].get<bool>());
  EXPECT_EQ(fell_back["dt"], automatic["dt"]);
  EXPECT_LE(fell_back["dt"].get<double>(), 1.25e-4);
  EXPECT_EQ(fell_back["trd"], automatic["trd"]);
  EXPECT_EQ(fell_back["final_com"], automatic["final_com"]);
  // A 0.01 m cube (1 g) would need about 1e-7 s, below kSmallestFallbackStep: it stays flagged.
  EXPECT_THROW(trd_of(test::placed(test::box(0.01, 0.01, 0.01)), 1e-3, true), IntegrationUnstable);
  // A body stable at 1 ms keeps it, unflagged.
  const nlohmann::json metre = trd_of(test::placed(test::box(1, 1, 1)), 1e-3, true);
  EXPECT_EQ(metre["dt"].get<double>(), 1e-3);
  EXPECT_FALSE(metre["authors_dt_unstable"].get<bool>());
}

TEST(ScaleGuard, AMetreCubeKeepsTheAuthorsStep) {
  // 1000 kg on four corners sinks m g / (4 ke) = 2.45 cm, 2.45 % of its height: warned, and stable at 1 ms.
  const nlohmann::json r = trd_of(test::placed(test::box(1, 1, 1)), 0);
  EXPECT_EQ(r["dt"].get<double>(), 1e-3);
  EXPECT_EQ(r["warnings"].size(), 1u);
  // A 1 m cube of a tenth the density sinks 0.245 %: no warning.
  const PhysicsProfile p = physics_profile("atlas3d");
  const Mesh cube = test::placed(test::box(1, 1, 1));
  const MassProperties mp = mass_properties(cube, p.mass, 100);
  const nlohmann::json light =
      TrdMetric().evaluate(MetricInput{"cube", cube, mp, p, ground_plane(), ContactSet::kAuto});
  EXPECT_TRUE(light["warnings"].empty()) << light["warnings"].dump();
}

TEST(ScaleGuard, ATwentyMetreBoxCarriesTheSinkWarning) {
  const nlohmann::json r = trd_of(test::placed(test::box(1, 1, 20)), 1e-3);
  ASSERT_EQ(r["warnings"].size(), 1u);
  EXPECT_NE(r["warnings"][0].get<std::string>().find("--extent 1"), std::string::npos);
  EXPECT_NEAR(r["settled_sink"].get<double>(), 20000 * 9.81 / (4 * 1e5), 1e-9);
}

TEST(ScaleGuard, AnEnergyGainNoForceSuppliesIsMeasured) {
  // A body at rest that is handed 1 J of kinetic energy and lifted 1 cm has gained 1 J + m g 0.01.
  const Mesh cube = test::placed(test::box(1, 1, 1));
  const PhysicsProfile p = physics_profile("atlas3d");
  const MassProperties mp = mass_properties(cube, p.mass, p.density);
  const SimModel<double> m = build_sim_model(cube, mp, p, ground_plane(), ContactSet::kAll, 0.01);
  SimState<double> s0, s;
  s0.x_com = mp.com;
  s = s0;
  s.v = Eigen::Vector3d(std::sqrt(2.0 / m.mass), 0, 0);
  s.x_com.z() += 0.01;
  EXPECT_NEAR(energy_gain(m, s0, s), 1.0 + m.mass * 9.81 * 0.01, 1e-9);
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(StableStepFallback, APerturbationSweepWithoutVerdictsRunsAgainAtTheStableStep) {
  // The 0.1 m cube has no verdict at 1 ms: with the fallback its sweep is the --dt auto sweep.
  const Mesh cube = test::placed(test::box(0.1, 0.1, 0.1));
  PhysicsProfile p = physics_profile("atlas3d");
  const MassProperties mp = mass_properties(cube, p.mass, p.density);
  PerturbationSettings st;
  st.phi_max = {0.0, 0.05};
  st.trials = 8;
  auto sweep = [&](double dt, bool fallback) {
    p.stable_step_fallback = fallback;
    PerturbationSettings s = st;
    s.sim.dt = dt;
    return PerturbationMetric(s).evaluate(MetricInput{"cube", cube, mp, p, ground_plane(), ContactSet::kAuto});
  };
  const nlohmann::json off = sweep(1e-3, false), fell_back = sweep(1e-3, true), automatic = sweep(0, true);
  EXPECT_EQ(off["perturbation"]["unstable_trials"][0].get<int>(), 8);  // every trial at phi_max = 0: no verdict
  EXPECT_FALSE(off["authors_dt_unstable"].get<bool>());
  EXPECT_TRUE(fell_back["authors_dt_unstable"].get<bool>());
  EXPECT_TRUE(fell_back["perturbation"]["authors_dt_unstable"].get<bool>());
  EXPECT_EQ(fell_back["perturbation"]["dt"], automatic["perturbation"]["dt"]);
  EXPECT_EQ(fell_back["perturbation"]["success_rate"], automatic["perturbation"]["success_rate"]);
  EXPECT_EQ(fell_back["perturbation"]["unstable_trials"], nlohmann::json({0, 0}));
  EXPECT_EQ(fell_back["perturbation"]["success_rate"][0].get<double>(), 1.0);  // a cube at rest stands
}

TEST(StableStepFallback, TheNativeDsoRunFallsBackAndRecordsItsStep) {
  // DSO scales every body to a 1 m box: at 1 kg/m^3 the unit cube weighs 1 kg, unstable at 1 ms.
  const Mesh cube = test::placed(test::box(0.3, 0.3, 0.3));
  PhysicsProfile p = physics_profile("atlas3d");
  p.density = 1;
  const MassProperties mp = mass_properties(cube, p.mass, p.density);
  DsoSettings st;
  st.engine = DsoEngine::kNative;
  st.T = 2;
  const nlohmann::json r = DsoMetric(st).evaluate(MetricInput{"cube", cube, mp, p, ground_plane(), ContactSet::kAuto});
  EXPECT_TRUE(r["authors_dt_unstable"].get<bool>()) << r.dump();
  EXPECT_LT(r["dso_native_dt"].get<double>(), 1e-3);
  EXPECT_LT(r["dso_angle_deg"].get<double>(), 1.0);  // the cube stands
  p.stable_step_fallback = false;
  const nlohmann::json off =
      DsoMetric(st).evaluate(MetricInput{"cube", cube, mp, p, ground_plane(), ContactSet::kAuto});
  EXPECT_TRUE(off["dso_angle_deg"].is_null());
  EXPECT_NE(off["dso_native_error"].get<std::string>().find("integration_unstable"), std::string::npos);
}

}  // namespace
}  // namespace atlas
