// The validation report finds each kind of defect it names, and only it.
#include <gtest/gtest.h>

#include "engine/mesh/validate_mesh.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

Mesh without_last_face(Mesh m) {
  m.F.conservativeResize(m.F.rows() - 1, 3);
  return m;
}

TEST(ValidateMesh, ClosedBoxIsClean) {
  const ValidationReport r = validate_mesh(test::box(1, 2, 3, Eigen::Vector3d::Zero(), 2));
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_NEAR(r.signed_volume, 6.0, 1e-12);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(ValidateMesh, OpenFlippedNonManifoldDegenerateAndSplit) {
  const ValidationReport open = validate_mesh(without_last_face(test::box(1, 1, 1)));
  EXPECT_FALSE(open.closed);
  EXPECT_EQ(open.boundary_edges, 3);

  Mesh flipped = test::box(1, 1, 1);
  std::swap(flipped.F(0, 1), flipped.F(0, 2));
  EXPECT_EQ(validate_mesh(flipped).inconsistent_edges, 3);

  Mesh fin = test::box(1, 1, 1);  // a third face on an existing edge
  fin.V.conservativeResize(fin.V.rows() + 1, 3);
  fin.V.row(fin.V.rows() - 1) << 3, 3, 3;
  fin.F.conservativeResize(fin.F.rows() + 1, 3);
  fin.F.row(fin.F.rows() - 1) << fin.F(0, 0), fin.F(0, 1), static_cast<int>(fin.V.rows() - 1);
  EXPECT_GE(validate_mesh(fin).non_manifold_edges, 1);
  EXPECT_FALSE(validate_mesh(fin).closed);

  Mesh degenerate = test::box(1, 1, 1);
  degenerate.F.conservativeResize(degenerate.F.rows() + 1, 3);
  degenerate.F.row(degenerate.F.rows() - 1) << 0, 0, 1;
  EXPECT_EQ(validate_mesh(degenerate).degenerate_faces, 1);

  const Mesh two = test::merge(test::box(1, 1, 1), test::box(1, 1, 1, Eigen::Vector3d(5, 0, 0)), false);
  EXPECT_EQ(validate_mesh(two).components, 2);

  const Mesh inside_out =
      test::merge(Mesh{Eigen::MatrixX3d(0, 3), Eigen::MatrixX3i(0, 3), {}, ""}, test::box(1, 1, 1), true);
  EXPECT_LT(validate_mesh(inside_out).signed_volume, 0);
  EXPECT_FALSE(validate_mesh(inside_out).warnings.empty());
}

TEST(ValidateMesh, SplitUvSeamIsNotAHole) {
  // Duplicate every vertex of one face (as a UV seam does): welding by position keeps it closed.
  Mesh m = test::box(1, 1, 1);
  const Eigen::Index base = m.V.rows();
  m.V.conservativeResize(base + 3, 3);
  for (int k = 0; k < 3; ++k) {
    m.V.row(base + k) = m.V.row(m.F(0, k));
    m.F(0, k) = static_cast<int>(base + k);
  }
  EXPECT_TRUE(validate_mesh(m).closed);
}

}  // namespace
}  // namespace atlas
