// One volume: a record's `volume` (evaluate and run) and the refinement's volumes are the enclosed
// volume, whatever the mass convention, also for far-apart parts that inflate Warp's count.
#include <gtest/gtest.h>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "harness/run/record.h"
#include "harness/run/refine_cost.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

TEST(RecordVolume, IsTheEnclosedVolumeInEveryPath) {
  // Two 0.5 m boxes 20 m apart: 0.25 m^3, which Warp's unsigned tetrahedra about the vertex mean
  // count many times over.
  Mesh a = test::box(0.5, 0.5, 0.5), b = test::box(0.5, 0.5, 0.5);
  b.V.col(0).array() += 20.0;
  Mesh two;
  two.V.resize(a.V.rows() + b.V.rows(), 3);
  two.V << a.V, b.V;
  two.F.resize(a.F.rows() + b.F.rows(), 3);
  two.F << a.F, (b.F.array() + int(a.V.rows())).matrix();
  place_upright(two, mass_properties(two, MassConvention::kExact, 1000).com);
  const double truth = 0.25;
  EXPECT_NEAR(enclosed_volume(two), truth, 1e-12);
  for (const MassConvention c : {MassConvention::kExact, MassConvention::kAtlas3d}) {
    Physics physics;
    physics.profile.mass = c;
    nlohmann::json record = nlohmann::json::object();
    fill_record("two", two, physics, MetricList{}, record, nullptr);
    EXPECT_NEAR(record["volume"].get<double>(), truth, 1e-12);
    EXPECT_NEAR(stand_summary(two, physics.profile)["volume"].get<double>(), truth, 1e-12);
  }
  Physics atlas3d;
  atlas3d.profile.mass = MassConvention::kAtlas3d;
  nlohmann::json record = nlohmann::json::object();
  fill_record("two", two, atlas3d, MetricList{}, record, nullptr);
  EXPECT_GT(record["mass_volume"].get<double>(), 10 * truth);  // the convention's own count, kept apart
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(RecordVolume, AThinShapesChangeIsReadAgainstItsBoundingBox) {
  // A 1 x 1 x 0.005 m plate (0.5 % of its 1 x 1 x 0.5 m box, with a 0.5 m post) thickened to
  // 0.01 m: +100 % of its own volume, about +1 % of the box's; a 1 m cube grown 1 % along x: +1 % of
  // its own volume, and read against it.
  auto plate_with_post = [](double thickness) {
    Mesh plate = test::box(1, 1, thickness, Eigen::Vector3d(0, 0, thickness / 2));
    const Mesh post = test::box(0.001, 0.001, 0.5, Eigen::Vector3d(0, 0, thickness + 0.25));
    Mesh m;
    m.V.resize(plate.V.rows() + post.V.rows(), 3);
    m.V << plate.V, post.V;
    m.F.resize(plate.F.rows() + post.F.rows(), 3);
    m.F << plate.F, (post.F.array() + int(plate.V.rows())).matrix();
    return m;
  };
  const PhysicsProfile p = physics_profile("exact");
  const nlohmann::json thin = refine_cost(plate_with_post(0.005), plate_with_post(0.01), p);
  EXPECT_EQ(thin["volume_change_basis"], "bounding box");
  EXPECT_NEAR(thin["volume_change_percent"].get<double>(), 100, 0.1);
  const double box = thin["bounding_box_volume"].get<double>();
  EXPECT_NEAR(box, 1 * 1 * 0.505, 1e-12);
  EXPECT_NEAR(thin["volume_change_reported_percent"].get<double>(), 100 * 0.005 / box, 1e-3);
  Mesh cube = test::box(1, 1, 1, Eigen::Vector3d(0, 0, 0.5)), wider = cube;
  wider.V.col(0) *= 1.01;
  const nlohmann::json solid = refine_cost(cube, wider, p);
  EXPECT_EQ(solid["volume_change_basis"], "volume");
  EXPECT_NEAR(solid["volume_change_reported_percent"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(solid["volume_change_reported_percent"], solid["volume_change_percent"]);
}

}  // namespace
}  // namespace atlas
