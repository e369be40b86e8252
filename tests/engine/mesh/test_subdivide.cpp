// Midpoint subdivision: the same surface (volume, area, closedness) with the input's vertices first
// and a midpoint per distinct edge appended, UVs interpolated, winding kept.
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/subdivide_midpoint.h"
#include "engine/mesh/validate_mesh.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

double area(const Mesh& m) {
  double a = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), r = m.V.row(m.F(f, 2));
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

TEST(SubdivideMidpoint, SameSurfaceWithTheInputsVerticesFirst) {
  Mesh box = test::box(0.3, 0.2, 0.5, Eigen::Vector3d(0.1, 0, 0.25));
  box.UV = box.V.leftCols(2);  // UVs that a midpoint must interpolate
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < box.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(box.F(f, k), box.F(f, (k + 1) % 3)));
  const Mesh one = subdivide_midpoint(box, 1);
  EXPECT_EQ(one.V.rows(), box.V.rows() + Eigen::Index(edges.size()));  // 8 + 18
  EXPECT_EQ(one.F.rows(), 4 * box.F.rows());
  EXPECT_TRUE(one.V.topRows(box.V.rows()) == box.V);
  for (Eigen::Index i = box.V.rows(); i < one.V.rows(); ++i) {
    // Each new vertex is the midpoint of one input edge, and its UV that edge's mean.
    int found = 0;
    for (const auto& [a, b] : edges)
      if ((one.V.row(i) - 0.5 * (box.V.row(a) + box.V.row(b))).norm() < 1e-15) {
        ++found;
        EXPECT_LT((one.UV.row(i) - 0.5 * (box.UV.row(a) + box.UV.row(b))).norm(), 1e-15);
      }
    EXPECT_EQ(found, 1) << "vertex " << i;
  }
  for (int levels : {1, 2, 3}) {
    const Mesh m = subdivide_midpoint(box, levels);
    const MassProperties a = exact_mass_properties(box.V, box.F, 1000), b = exact_mass_properties(m.V, m.F, 1000);
    EXPECT_NEAR(b.volume, a.volume, 1e-15) << levels;
    EXPECT_LT((b.com - a.com).norm(), 1e-15) << levels;
    EXPECT_NEAR(area(m), area(box), 1e-14) << levels;
    const ValidationReport v = validate_mesh(m);
    EXPECT_TRUE(v.closed) << levels;
    EXPECT_EQ(v.inconsistent_edges, 0) << levels;
    EXPECT_EQ(subdivision_levels_for(box, m.V.rows()), levels);  // the count it predicts is the count it makes
    EXPECT_EQ(subdivision_levels_for(box, m.V.rows() + 1, 4), levels + 1);
  }
  EXPECT_EQ(subdivision_levels_for(box, 8), 0);
  EXPECT_EQ(subdivision_levels_for(box, 100000000, 3), 3);  // capped
  EXPECT_THROW(subdivide_midpoint(box, -1), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
