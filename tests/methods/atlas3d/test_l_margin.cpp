// L_margin, the static margin as a loss: the closed form of a box, agreement with the metrics'
// static stability, central finite differences, and translation invariance.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/mesh/mass_properties.h"
#include "methods/atlas3d/l_margin.h"
#include "metrics/static_stability.h"
#include "tests/support/finite_difference.h"
#include "tests/support/generic_shapes.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// A 0.2 x 0.2 x 0.6 box standing on z = 0 (margin atan(0.1 / 0.3) = 0.3218 rad).
Mesh tall_box() { return test::box(0.2, 0.2, 0.6, Eigen::Vector3d(0, 0, 0.3), 2); }

/// The tall box with its bottom corners jittered (a unique lowest vertex, generic polygon) and its
/// upper part sheared along +x by `shear` per metre of height.
Mesh leaning_box(double shear) {
  Mesh m = test::perturbed(tall_box(), 1e-3, 7);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.V(i, 0) += shear * m.V(i, 2);
  return m;
}

TEST(LMargin, BoxClosedForm) {
  const Mesh m = tall_box();
  MarginSettings s;
  s.target_rad = 0.3;  // below the box's margin
  EXPECT_EQ(L_margin(m.V, m.F, s).value, 0.0);
  s.target_rad = 0.4;  // above it: each of the four edges is 0.3 tan(0.4) - 0.1 short
  const LossValue L = L_margin(m.V, m.F, s);
  EXPECT_NEAR(L.value, 4 * (0.3 * std::tan(0.4) - 0.1), 1e-12);
  // Widening the base helps: the bottom corners are pushed outward (x gradient against x).
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) == 0 && std::abs(m.V(i, 0)) == 0.1 && std::abs(m.V(i, 1)) == 0.1) {
      EXPECT_LT(L.gradient(i, 0) * m.V(i, 0), 0.0) << "corner " << i;
    }
}

TEST(LMargin, ZeroExactlyWhenTheStaticMarginReachesTheTarget) {
  for (double shear : {0.0, 0.1, 0.2, 0.4}) {
    const Mesh m = leaning_box(shear);
    const double height = m.V.col(2).maxCoeff() - m.V.col(2).minCoeff();
    MarginSettings s;
    const StaticStability st = static_stability(m.V, signed_volume_centroid(m.V, m.F), s.band * height);
    s.target_rad = st.margin_rad - 1e-6;
    if (s.target_rad >= 0) {
      EXPECT_EQ(L_margin(m.V, m.F, s).value, 0.0) << "shear " << shear;
    }
    s.target_rad = std::max(st.margin_rad + 1e-6, 1e-6);
    EXPECT_GT(L_margin(m.V, m.F, s).value, 0.0) << "shear " << shear;
  }
}

TEST(LMargin, GradientMatchesCentralDifferences) {
  // Sheared so far that the centre of mass projects outside the base: edges on both sides of the
  // hinge, the centre of mass's path and the corners' paths all take part.
  const Mesh m = leaning_box(0.4);
  const double height = m.V.col(2).maxCoeff() - m.V.col(2).minCoeff();
  const StaticStability st = static_stability(m.V, signed_volume_centroid(m.V, m.F), 0.005 * height);
  ASSERT_FALSE(st.standable);
  MarginSettings s;
  s.target_rad = 0.2;
  const LossValue L = L_margin(m.V, m.F, s);
  ASSERT_GT(L.value, 0);
  const double error = test::gradient_error(
      "L_margin", [&](const Eigen::MatrixX3d& W) { return L_margin(W, m.F, s).value; }, L.gradient, m.V, 1e-7);
  EXPECT_LT(error, 1e-5);
}

TEST(LMargin, TranslationInvariant) {
  const Mesh m = leaning_box(0.2);
  MarginSettings s;
  s.target_rad = 0.3;
  const LossValue L = L_margin(m.V, m.F, s);
  ASSERT_GT(L.value, 0);
  const Eigen::MatrixX3d moved = m.V.rowwise() + Eigen::RowVector3d(2.0, -1.0, 0.5);
  EXPECT_NEAR(L_margin(moved, m.F, s).value, L.value, 1e-12);
  const double scale = L.gradient.cwiseAbs().colwise().sum().maxCoeff();
  EXPECT_LT(L.gradient.colwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale);
}

TEST(LMargin, RejectsATargetOfARightAngleAndANonFiniteVertex) {
  const Mesh m = tall_box();
  MarginSettings s;
  s.target_rad = M_PI / 2;
  EXPECT_THROW(L_margin(m.V, m.F, s), std::invalid_argument);
  Mesh bad = m;
  bad.V(0, 2) = std::nan("");
  EXPECT_THROW(L_margin(bad.V, bad.F, MarginSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
