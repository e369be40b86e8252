// The cut-plane baseline: a tilted cylinder that falls stands after the smallest cut of the
// search, on a cap of the analytic ellipse's area; a prism leaning past its footprint at every
// cut height is reported as not fixable and returned unchanged; the log says what changed.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "engine/mesh/mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/validate_mesh.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/placed_body.h"
#include "methods/cut_plane/cut_plane_method.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

// TRD and static margin of `m` under the atlas3d profile, placed as the run places it.
std::pair<double, double> trd_and_margin(Mesh m) {
  const PhysicsProfile p = physics_profile("atlas3d");
  place_upright(m, mass_properties(m, p.mass, p.density).com);
  const MassProperties mp = mass_properties(m, p.mass, p.density);
  const double height = m.V.col(2).maxCoeff() - m.V.col(2).minCoeff();
  return {trd(PlacedBody(m, mp, p, ground_plane()).record(0, 0, SimSettings{}).trajectory),
          static_stability(m.V, mp.com, 0.005 * height).margin_rad};
}

// The area of the horizontal section at height h of a cylinder of radius r tilted by theta and
// resting on its rim (lowest point at z = 0): the ellipse of semi-axes r / cos(theta) and r, less
// what lies beyond the base's plane. The base's line is at d = (h - r sin) / (sin cos) from the
// ellipse's centre along its major axis; with t = d / a clamped to [-1, 1], the part on the body's
// side is a b (t sqrt(1 - t^2) + asin t + pi / 2): pi a b once h >= 2 r sin(theta).
double section_area(double r, double theta, double h) {
  const double a = r / std::cos(theta), b = r;
  const double t = std::clamp((h - r * std::sin(theta)) / (std::sin(theta) * std::cos(theta)) / a, -1.0, 1.0);
  return a * b * (t * std::sqrt(1 - t * t) + std::asin(t) + M_PI / 2);
}

TEST(CutPlane, TiltedCylinderStandsOnTheEllipse) {
  const double r = 0.12, theta = 12 * M_PI / 180;
  const int n = 128;
  const Mesh tilted = test::on_ground(test::rotated(test::cylinder(r, 1.0, n, 0, 8), test::about_x(theta)));
  ASSERT_GT(trd_and_margin(tilted).first, 0.02);  // as given it rocks onto its base: a faller
  RefineLog log;
  const Mesh out = CutPlaneMethod().refine(tilted, MethodConfig{}, &log);
  ASSERT_TRUE(log.changes["cut"].get<bool>()) << log.stop_reason;
  const auto [t, margin] = trd_and_margin(out);
  EXPECT_LT(t, 0.02) << log.stop_reason;
  EXPECT_GT(margin, 0);
  const double h = log.changes["h"].get<double>(), height = tilted.V.col(2).maxCoeff();
  EXPECT_LE(h, 0.1 * height + 1e-12);
  // The search's smallest cut: every smaller h of the grid failed.
  for (const IterationRecord& it : log.iterations)
    if (it.terms[0].raw < h - 1e-12) EXPECT_TRUE(it.terms[1].raw <= 0 || it.terms[3].raw >= 0.02);
  EXPECT_NEAR(log.changes["cap_area"].get<double>() / section_area(r, theta, h), 1.0, 0.01) << "h = " << h;
  // and above the base's highest point the section is the whole ellipse
  EXPECT_DOUBLE_EQ(section_area(r, theta, 2.5 * r * std::sin(theta)), M_PI * r * r / std::cos(theta));
  EXPECT_TRUE(validate_mesh(out).closed);
  EXPECT_GT(log.changes["vertices_appended"].get<int>(), 0);
  EXPECT_NE(log.stop_reason.find("stands: cut at h"), std::string::npos);
}

TEST(CutPlane, LeaningPastEveryFootprintIsNotFixable) {
  // The top moved 0.6 x height: the centre of mass projects 0.3 m from the base centre, and every
  // section up to 20 % of the height is a 0.1 m disc at most 0.12 m from it.
  const Mesh leaning = test::cylinder(0.1, 1.0, 48, 0.6, 10);
  RefineLog log;
  const Mesh out = CutPlaneMethod().refine(leaning, MethodConfig{}, &log);
  EXPECT_FALSE(log.changes["cut"].get<bool>());
  EXPECT_NE(log.stop_reason.find("not fixable: the centre of mass projects outside every cap"), std::string::npos)
      << log.stop_reason;
  EXPECT_EQ(out.V, leaning.V);
  EXPECT_EQ(out.F, leaning.F);
  EXPECT_EQ(log.iterations.size(), 40u);
}

TEST(CutPlane, ABoxLeaning16DegreesNeedsTheMarginThePenaltyContactHolds) {
  // 0.2 x 0.2 x 0.8 m leaning 16 degrees (static margin -2 degrees): a cut at 8 % of the height
  // already puts the centre of mass over the cap, but under the springs the box still tips until
  // the margin is about 2 degrees (17-18.5 % of the height, with the triangulation's centre of mass
  // under profile atlas3d); the default search reaches it and stops there.
  const Mesh box = test::on_ground(test::rotated(test::box(0.2, 0.2, 0.8, Eigen::Vector3d(0, 0, 0.4)),
                                                  test::about_x(16 * M_PI / 180)));
  ASSERT_LT(trd_and_margin(box).second, 0);
  RefineLog log;
  const Mesh out = CutPlaneMethod().refine(box, MethodConfig{}, &log);
  ASSERT_TRUE(log.changes["cut"].get<bool>()) << log.stop_reason;
  const double height = box.V.col(2).maxCoeff() - box.V.col(2).minCoeff();
  const double fraction = log.changes["h"].get<double>() / height;
  EXPECT_GE(fraction, 0.165) << log.stop_reason;
  EXPECT_LE(fraction, 0.19) << log.stop_reason;
  const auto [t, margin] = trd_and_margin(out);
  EXPECT_LT(t, 0.02);
  EXPECT_GT(margin * 180 / M_PI, 1.9);
  // Every smaller cut with a positive margin (from 8 %) still fell.
  int positive_but_fell = 0;
  for (const IterationRecord& it : log.iterations)
    if (it.terms[0].raw < log.changes["h"].get<double>() - 1e-12 && it.terms[1].raw > 0) {
      EXPECT_GE(it.terms[3].raw, 0.02);
      ++positive_but_fell;
    }
  EXPECT_GE(positive_but_fell, 15);
}

TEST(CutPlane, StandingInputIsNotCut) {
  RefineLog log;
  const Mesh box = test::on_ground(test::box(0.4, 0.4, 0.3));
  const Mesh out = CutPlaneMethod().refine(box, MethodConfig{}, &log);
  EXPECT_EQ(out.V, box.V);
  EXPECT_NE(log.stop_reason.find("already stands"), std::string::npos);
}

TEST(CutPlane, ConfigIsChecked) {
  MethodConfig c;
  c.values = {{"steps", 0}};
  c.source = "cp.json";
  EXPECT_THROW(CutPlaneMethod().resolved_config(c), std::invalid_argument);
  c.values = {{"height", 0.1}};
  try {
    CutPlaneMethod().resolved_config(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cp.json: unknown key 'height'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace atlas
