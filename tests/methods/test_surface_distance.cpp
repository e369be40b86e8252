// Chamfer and Hausdorff distances between surfaces (metrics/surface_distance): identical meshes
// give 0, concentric spheres give the difference of their radii.
#include <gtest/gtest.h>

#include "mesh/shapes.h"
#include "metrics/surface_distance.h"

namespace atlas {
namespace {

TEST(SurfaceDistance, IdenticalMeshesAreZero) {
  const Mesh s = test::sphere(0.5, 3);
  const SurfaceDistance d = surface_distance(s, s);
  EXPECT_LT(d.chamfer, 1e-12);
  EXPECT_LT(d.hausdorff, 1e-12);
  EXPECT_NEAR(d.diagonal, std::sqrt(3.0), 1e-2);
}

TEST(SurfaceDistance, ConcentricSpheresDifferByTheirRadii) {
  // Geodesic spheres of 5120 faces: a chord sits at most r (1 - cos(edge/2r)) ~ 4e-4 r inside the sphere.
  const Mesh a = test::sphere(1.0, 4), b = test::sphere(1.1, 4);
  SurfaceDistanceSettings s;
  s.samples = 5000;
  const SurfaceDistance d = surface_distance(a, b, s);
  EXPECT_NEAR(d.chamfer, 0.1, 2e-3);
  EXPECT_NEAR(d.hausdorff, 0.1, 2e-3);
  EXPECT_NEAR(d.a_to_b_mean, d.b_to_a_mean, 2e-3);
}

TEST(SurfaceDistance, ALocalBumpMovesHausdorffMoreThanChamfer) {
  const Mesh a = test::sphere(1.0, 3);
  Mesh b = a;
  b.V.row(0) *= 1.3;  // one vertex pulled out by 0.3
  const SurfaceDistance d = surface_distance(a, b);
  EXPECT_NEAR(d.hausdorff, 0.3, 1e-9);
  EXPECT_LT(d.chamfer, 0.01);
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(SurfaceDistance, APreparedReferenceGivesTheSameDistances) {
  // The refinement measures every iterate against its input prepared once: same samples, same values.
  const Mesh a = test::sphere(1.0, 3), b = test::sphere(1.05, 3), c = test::box(1, 1, 1, Eigen::Vector3d::Zero(), 4);
  SurfaceDistanceSettings s;
  s.samples = 3000;
  const SurfaceReference ref(a, s);
  for (const Mesh* other : {&b, &c}) {
    const SurfaceDistance once = surface_distance(a, *other, s), prepared = ref.distance_to(*other);
    EXPECT_EQ(prepared.chamfer, once.chamfer);
    EXPECT_EQ(prepared.hausdorff, once.hausdorff);
    EXPECT_EQ(prepared.a_to_b_mean, once.a_to_b_mean);
    EXPECT_EQ(prepared.b_to_a_max, once.b_to_a_max);
    EXPECT_EQ(prepared.diagonal, once.diagonal);
    EXPECT_GT(prepared.chamfer, 0.0);
  }
}

}  // namespace
}  // namespace atlas
