// A horizontal plane cut against closed forms: the cap of a tilted cylinder is the ellipse of area
// pi r^2 / cos(theta), a hollow cylinder's cap is an annulus, and the result is closed and keeps
// the order and UVs of the vertices above the plane.
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/plane_cut.h"
#include "engine/mesh/validate_mesh.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

// The signed volume of a closed surface: positive when it is wound outwards throughout.
double signed_volume(const Mesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    v += m.V.row(m.F(f, 0)).dot(m.V.row(m.F(f, 1)).cross(m.V.row(m.F(f, 2)))) / 6;
  return v;
}

// The area of a regular n-gon inscribed in a circle of radius r.
double polygon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2 * M_PI / n); }

TEST(PlaneCut, TiltedCylinderCapIsTheEllipse) {
  const double r = 0.1, theta = 15 * M_PI / 180;
  const int n = 64;
  Mesh m = test::on_ground(test::rotated(test::cylinder(r, 1.0, n), test::about_x(theta)));
  m.UV.resize(m.V.rows(), 2);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) m.UV.row(i) << double(i), 0.5;
  const double h = 0.08;  // above 2 r sin(theta) = 0.052: the plane crosses the side wall only
  const PlaneCut cut = cut_below_plane(m, h);
  const double ellipse = M_PI * r * r / std::cos(theta);
  EXPECT_NEAR(cut.cap_area / ellipse, 1.0, 0.01);
  EXPECT_NEAR(cut.cap_area, polygon_area(r, n) / std::cos(theta), 1e-9);  // the cut of the 64-gon prism, exactly
  EXPECT_EQ(cut.cap_loops, 1);
  EXPECT_EQ(cut.new_vertices, 2 * n);  // each side quad: its vertical edge and its diagonal
  const ValidationReport v = validate_mesh(cut.mesh);
  EXPECT_TRUE(v.closed);
  EXPECT_EQ(v.inconsistent_edges, 0);
  // The kept vertices keep their order and UVs; the new ones sit on the plane.
  int k = 0;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) > h) {
      EXPECT_EQ(cut.mesh.V.row(k), m.V.row(i));
      EXPECT_EQ(cut.mesh.UV(k, 0), double(i));
      ++k;
    }
  EXPECT_EQ(k, cut.kept_vertices);
  for (Eigen::Index i = k; i < cut.mesh.V.rows(); ++i) EXPECT_DOUBLE_EQ(cut.mesh.V(i, 2), h);
  // The cap faces down, so the solid's volume is positive: the prism above the plane.
  EXPECT_GT(signed_volume(cut.mesh), 0.9 * signed_volume(m));
  EXPECT_LT(signed_volume(cut.mesh), signed_volume(m));
}

TEST(PlaneCut, HollowCylinderCapIsAnAnnulus) {
  const double R = 0.2, r = 0.1;
  const int n = 48;
  Mesh outer = test::cylinder(R, 1.0, n), inner = test::cylinder(r, 0.8, n);
  inner.V.col(2).array() += 0.1;
  const Mesh hollow = test::merge(outer, inner, true);
  const PlaneCut cut = cut_below_plane(hollow, 0.3);
  EXPECT_EQ(cut.cap_loops, 2);
  EXPECT_NEAR(cut.cap_area, polygon_area(R, n) - polygon_area(r, n), 1e-9);
  EXPECT_TRUE(validate_mesh(cut.mesh).closed);
  EXPECT_NEAR(signed_volume(cut.mesh), 0.7 * polygon_area(R, n) - 0.6 * polygon_area(r, n), 1e-9);
}

TEST(PlaneCut, NothingAboveIsAnError) {
  EXPECT_THROW(cut_below_plane(test::cylinder(0.1, 1.0, 16), 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
