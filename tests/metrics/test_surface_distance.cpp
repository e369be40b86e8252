// Chamfer and Hausdorff distances between surfaces (metrics/surface_distance): identical meshes
// give 0, concentric spheres give the difference of their radii; the Embree closest-point search
// finds the same minimum as a search over every triangle.
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "engine/query/embree_scene.h"
#include "metrics/surface_distance.h"
#include "tests/support/shapes.h"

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

TEST(ClosestOnTriangle, EachRegionGivesItsNearestPoint) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closest_on_triangle({0.2, 0.3, 0.7}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));  // face
  EXPECT_TRUE(closest_on_triangle({-1, -1, 0.5}, a, b, c).isApprox(a));                               // vertex a
  EXPECT_TRUE(closest_on_triangle({2, -0.5, 0}, a, b, c).isApprox(b));                                // vertex b
  EXPECT_TRUE(closest_on_triangle({-0.5, 3, 1}, a, b, c).isApprox(c));                                // vertex c
  EXPECT_TRUE(closest_on_triangle({0.5, -2, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));       // edge ab
  EXPECT_TRUE(closest_on_triangle({-2, 0.5, 0}, a, b, c).isApprox(Eigen::Vector3d(0, 0.5, 0)));       // edge ac
  EXPECT_TRUE(closest_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));        // edge bc
}

TEST(EmbreeScene, FindsTheMinimumOverEveryTriangle) {
  Mesh m = test::sphere(1.0, 3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.V.row(i) *= 1 + 0.2 * u(rng);  // a bumpy, non-convex surface
  const EmbreeScene scene(m.V, m.F);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      best = std::min(best,
                      (closest_on_triangle(q, m.V.row(m.F(f, 0)), m.V.row(m.F(f, 1)), m.V.row(m.F(f, 2))) - q).norm());
    const ClosestPoint c = scene.closest(q);
    ASSERT_EQ(c.distance, best) << "query " << k;
    EXPECT_NEAR((c.point - q).norm(), best, 1e-15);
  }
}

TEST(EmbreeScene, RefusesTrianglesOutsideTheVertices) {
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i T(1, 3);
  T << 0, 1, 3;
  EXPECT_THROW(EmbreeScene(V, T), std::invalid_argument);
  EXPECT_THROW(EmbreeScene(V, Eigen::MatrixX3i(0, 3)), std::invalid_argument);
}

}  // namespace
}  // namespace atlas

namespace atlas {
namespace {

TEST(SurfaceDistance, TheCounterpartBoundIsAboveTheChamferDistance) {
  // Iterates with the input's faces: moved along the normal the bound is tight (a sphere's radius
  // change), moved along the surface it is loose but still above; never below the searched value.
  const Mesh a = test::sphere(1.0, 3);
  SurfaceDistanceSettings s;
  s.samples = 2000;
  const SurfaceReference ref(a, s);
  EXPECT_EQ(ref.chamfer_bound(a), 0.0);
  Mesh grown = a;
  grown.V *= 1.01;
  const double exact_grown = ref.distance_to(grown).chamfer, bound_grown = ref.chamfer_bound(grown);
  EXPECT_GE(bound_grown, exact_grown);
  EXPECT_LT(bound_grown, 1.05 * exact_grown);  // nearly normal motion: the counterpart is nearly the nearest point
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int trial = 0; trial < 5; ++trial) {
    Mesh b = a;
    for (Eigen::Index i = 0; i < b.V.rows(); ++i) b.V.row(i) += Eigen::RowVector3d(n(rng), n(rng), n(rng));
    const double exact = ref.distance_to(b).chamfer, bound = ref.chamfer_bound(b);
    EXPECT_GE(bound, exact) << "trial " << trial;
    EXPECT_LT(bound, 3 * exact) << "trial " << trial;
  }
  // Another mesh, or one face without area: no bound.
  EXPECT_EQ(ref.chamfer_bound(test::sphere(1.0, 2)), std::numeric_limits<double>::infinity());
  Mesh flat = a;
  flat.V.row(flat.F(0, 1)) = flat.V.row(flat.F(0, 0));
  EXPECT_EQ(ref.chamfer_bound(flat), std::numeric_limits<double>::infinity());
}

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
