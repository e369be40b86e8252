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
