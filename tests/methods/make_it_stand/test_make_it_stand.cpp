// Make-It-Stand's carving: a box with an off-centre heavy part stands after carving, the mass it
// loses is the emptied voxels' volume times the density, the outer surface is written to the OBJ
// byte for byte as given, the run refuses to judge it under atlas3d, and it says "stands" only
// when the simulated run agrees (issue 35 §1's arm: carved to 0.02 rad it still tips).
#include <sstream>

#include <gtest/gtest.h>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/save_obj.h"
#include "engine/mesh/solid_voxels.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/placed_body.h"
#include "methods/make_it_stand/make_it_stand_method.h"
#include "metrics/placed_verdict.h"
#include "metrics/static_stability.h"
#include "metrics/trd.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

// A 0.3 m square foot 0.1 m high, under a 0.7 x 0.3 x 0.4 m block reaching 0.4 m past it in +x:
// the centre of mass projects 0.03 m outside the foot.
Mesh overhang() {
  const Mesh foot = test::box(0.3, 0.3, 0.1, Eigen::Vector3d(0, 0, 0.05));
  const Mesh block = test::box(0.7, 0.3, 0.4, Eigen::Vector3d(0.2, 0, 0.3));
  return test::merge(foot, block, false);
}

// Issue 35 §1's shape: a 0.3 x 0.3 x 0.1 m foot, a 0.1 x 0.1 m column to 0.6 m, and a 0.2 x 0.2 m
// arm at its top reaching `arm` m beyond the column along +x (0.5: the COM 2.6 cm outside the foot).
Mesh foot_column_arm(double arm) {
  const Mesh foot = test::box(0.3, 0.3, 0.1, Eigen::Vector3d(0, 0, 0.05), 4);
  const Mesh column = test::box(0.1, 0.1, 0.5, Eigen::Vector3d(0, 0, 0.35), 2);
  const Mesh bar = test::box(arm, 0.2, 0.2, Eigen::Vector3d(0.05 + arm / 2, 0, 0.5), 2);
  return test::merge(test::merge(foot, column, false), bar, false);
}

// The raw value of the term `name` of a log's iteration.
double term(const IterationRecord& it, const std::string& name) {
  for (const TermValue& t : it.terms)
    if (t.name == name) return t.raw;
  ADD_FAILURE() << "no term " << name;
  return 0;
}

double toppling_angle(const Mesh& m, const PhysicsProfile& p) {
  const MassProperties mp = mass_properties(m, p.mass, p.density);
  return static_stability(m.V, mp.com, 0.005 * m.V.col(2).maxCoeff()).margin_rad;
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  return out;
}

TEST(SolidVoxels, BoxVolumeFromItsVoxels) {
  const SolidVoxels g = solid_voxels(test::box(0.4, 0.2, 0.3, Eigen::Vector3d(0, 0, 0.15)), 40);
  size_t n = 0;
  for (char c : g.inside) n += c;
  EXPECT_NEAR(double(n) * g.size * g.size * g.size, 0.4 * 0.2 * 0.3, 0.4 * 0.2 * 0.3 * 0.02);
}

TEST(MakeItStand, OverhangStandsAfterCarving) {
  const PhysicsProfile exact = physics_profile("exact");
  const Mesh in = overhang();
  ASSERT_LT(toppling_angle(in, exact), 0);  // falls as given
  RefineLog log;
  const Mesh out = MakeItStandMethod().refine(in, MethodConfig{}, &log);
  ASSERT_TRUE(log.changes["carved"].get<bool>()) << log.stop_reason;
  EXPECT_GE(toppling_angle(out, exact), 0.02 - 1e-9) << log.stop_reason;
  // The mass lost is the emptied voxels' volume times the density.
  const double lost =
      mass_properties(in, exact.mass, exact.density).mass - mass_properties(out, exact.mass, exact.density).mass;
  const double expected = exact.density * log.changes["carved_volume"].get<double>();
  EXPECT_NEAR(lost / expected, 1.0, 0.02);
  EXPECT_GT(log.changes["voxels_carved"].get<int>(), 0);
  EXPECT_TRUE(placed_verdict(out, exact, 0.005).stands);
  // With a wider toppling angle it stands in simulation too.
  MethodConfig wide;
  wide.values = {{"theta", 0.15}};
  Mesh placed = MakeItStandMethod().refine(in, wide, nullptr);
  place_upright(placed, mass_properties(placed, exact.mass, exact.density).com);
  const MassProperties mp = mass_properties(placed, exact.mass, exact.density);
  EXPECT_LT(trd(PlacedBody(placed, mp, exact, ground_plane()).record(0, 0, SimSettings{}).trajectory), 0.02);
}

TEST(MakeItStand, ArmStandsOnlyWhenTheSimulatorAgrees) {
  const PhysicsProfile exact = physics_profile("exact");
  const Mesh in = foot_column_arm(0.5);
  ASSERT_NEAR(toppling_angle(in, exact), -std::atan2(0.0265, 0.359), 2e-3);  // 2.6 cm outside, COM 0.36 m up
  RefineLog log;
  const Mesh out = MakeItStandMethod().refine(in, MethodConfig{}, &log);
  ASSERT_TRUE(log.changes["carved"].get<bool>()) << log.stop_reason;
  // Carved to the default 0.02 rad, the body is statically standable and the simulator tips it
  // (the penalty contact: tests/reference/test_margin_under_contact.py); the target was raised.
  ASSERT_GE(log.iterations.size(), 2u) << log.stop_reason;
  EXPECT_NEAR(term(log.iterations[0], "margin_rad"), 0.02, 1e-3);
  EXPECT_GT(term(log.iterations[0], "trd"), 0.1);
  EXPECT_GT(log.changes["theta_used"].get<double>(), 0.02);
  EXPECT_EQ(log.stop_reason.rfind("stands", 0), 0u) << log.stop_reason;
  const PlacedVerdict check = placed_verdict(out, exact, 0.005);
  EXPECT_TRUE(check.stands) << "TRD " << check.trd << ", margin " << check.margin_rad;
  EXPECT_NEAR(check.trd, log.changes["trd_after"].get<double>(), 1e-12);
  // A solid twin with the COM 6 mm inside the foot (arm 0.425 m), no cavity, tips the same way:
  // it is the contact, not the carved body's model.
  const PlacedVerdict twin = placed_verdict(foot_column_arm(0.425), exact, 0.005);
  EXPECT_GT(twin.margin_rad, 0.015);
  EXPECT_GT(twin.trd, 0.1);
  EXPECT_FALSE(twin.stands);
}

TEST(MakeItStand, AtThetaMaxItIsNotFixable) {
  MethodConfig capped;
  capped.values = {{"theta_max", 0.02}};
  RefineLog log;
  const Mesh in = foot_column_arm(0.5);
  EXPECT_EQ(MakeItStandMethod().refine(in, capped, &log).V, in.V);
  EXPECT_NE(log.stop_reason.find("theta_max"), std::string::npos) << log.stop_reason;
  EXPECT_NE(log.stop_reason.find("TRD"), std::string::npos) << log.stop_reason;
  MethodConfig below;
  below.values = {{"theta", 0.05}, {"theta_max", 0.02}};
  below.source = "mis.json";
  EXPECT_THROW(MakeItStandMethod().refine(in, below, nullptr), std::invalid_argument);
}

TEST(MakeItStand, OuterSurfaceIsByteIdenticalInTheObj) {
  Mesh in = overhang();
  in.UV.resize(in.V.rows(), 2);
  for (Eigen::Index i = 0; i < in.V.rows(); ++i) in.UV.row(i) << 0.01 * double(i), 0.5;
  RefineLog log;
  const Mesh out = MakeItStandMethod().refine(in, MethodConfig{}, &log);
  ASSERT_TRUE(log.changes["carved"].get<bool>());
  const std::string a = obj_text(in), b = obj_text(out);
  for (const std::string prefix : {"v ", "vt ", "f "}) {
    const std::vector<std::string> la = lines_starting(a, prefix), lb = lines_starting(b, prefix);
    ASSERT_GT(lb.size(), la.size()) << prefix;
    EXPECT_TRUE(std::equal(la.begin(), la.end(), lb.begin())) << prefix;
  }
}

TEST(MakeItStand, StandingInputIsNotCarved) {
  const Mesh box = test::box(0.4, 0.4, 0.3, Eigen::Vector3d(0, 0, 0.15));
  RefineLog log;
  EXPECT_EQ(MakeItStandMethod().refine(box, MethodConfig{}, &log).V, box.V);
  EXPECT_NE(log.stop_reason.find("already stands"), std::string::npos);
}

TEST(MakeItStand, HopelessShapeIsReported) {
  // Leaning 0.6 x its height: even a hollow shell keeps the centre of mass far outside the base.
  const Mesh leaning = test::cylinder(0.1, 1.0, 32, 0.6, 10);
  RefineLog log;
  const Mesh out = MakeItStandMethod().refine(leaning, MethodConfig{}, &log);
  EXPECT_EQ(out.V, leaning.V);
  EXPECT_NE(log.stop_reason.find("not fixable by carving"), std::string::npos) << log.stop_reason;
}

TEST(MakeItStand, MustBeJudgedUnderExact) { EXPECT_EQ(MakeItStandMethod().judged_under(), "exact"); }

}  // namespace
}  // namespace atlas
