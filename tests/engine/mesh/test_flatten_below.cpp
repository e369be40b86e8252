// flatten_below: the vertices under the plane are raised onto it and nothing else changes; the
// closed surface stays closed, and its volume shrinks by the cap's.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/mesh/flatten_below.h"
#include "engine/mesh/convention_mass_properties.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

TEST(FlattenBelow, RaisesTheCapOntoThePlaneAndKeepsTheRest) {
  const Mesh ball = test::sphere(0.5, 4);  // centred on the origin, lowest near z = -0.5
  int raised = -1;
  const Mesh flat = flatten_below(ball, -0.45, &raised);
  EXPECT_EQ(flat.F, ball.F);
  ASSERT_EQ(flat.V.rows(), ball.V.rows());
  int below = 0;
  for (Eigen::Index i = 0; i < ball.V.rows(); ++i) {
    if (ball.V(i, 2) < -0.45) {
      ++below;
      EXPECT_EQ(flat.V(i, 2), -0.45);
      EXPECT_EQ(flat.V(i, 0), ball.V(i, 0));
      EXPECT_EQ(flat.V(i, 1), ball.V(i, 1));
    } else {
      EXPECT_EQ(flat.V.row(i), ball.V.row(i));
    }
  }
  EXPECT_GT(below, 0);
  EXPECT_EQ(raised, below);
  EXPECT_DOUBLE_EQ(flat.V.col(2).minCoeff(), -0.45);
  // The cap cut off a sphere of radius r at depth d has volume pi d^2 (3 r - d) / 3: the flattened
  // polyhedron loses about that (the sphere is a polyhedron of 2562 vertices).
  const double v0 = mass_properties(ball, MassConvention::kExact, 1).volume;
  const double v1 = mass_properties(flat, MassConvention::kExact, 1).volume;
  const double cap = M_PI * 0.05 * 0.05 * (3 * 0.5 - 0.05) / 3;
  EXPECT_NEAR((v0 - v1) / cap, 1.0, 0.05);
  int none = -1;
  EXPECT_EQ(flatten_below(ball, -1.0, &none).V, ball.V);
  EXPECT_EQ(none, 0);
}

}  // namespace
}  // namespace atlas
