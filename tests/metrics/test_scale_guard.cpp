// Bodies too light or too heavy for the authors' absolute contact constants: a light body that the
// explicit penalty contact launches is flagged integration_unstable (no verdict) and stands under
// --dt auto; a heavy one carries the contact-sink warning.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/sim/step_loop.h"
#include "metrics/standard_metrics.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

nlohmann::json trd_of(const Mesh& upright, double dt) {
  const PhysicsProfile p = physics_profile("atlas3d");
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
