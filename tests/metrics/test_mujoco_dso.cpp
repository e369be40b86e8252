// DSO's protocol in MuJoCo's C API (metrics/mujoco_dso): the scene DSO's script builds (welded,
// normalised, printed as it prints), a box that stands and a cone on its apex that falls.
#include <regex>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "metrics/mujoco_dso.h"
#include "tests/support/sim_fixture.h"

namespace atlas {
namespace {

/// The numbers of the XML attribute `name`.
std::vector<double> attribute(const std::string& xml, const std::string& name) {
  const std::smatch m = [&] {
    std::smatch out;
    std::regex_search(xml, out, std::regex(name + "=\"([^\"]*)\""));
    return out;
  }();
  std::vector<double> values;
  std::istringstream in(m[1].str());
  for (double v; in >> v;) values.push_back(v);
  return values;
}

TEST(MujocoDso, TheSceneIsWeldedAndNormalisedAsDsoDoes) {
  const Mesh box = test::placed(test::box(0.4, 0.2, 0.8));
  Mesh split = box;  // every vertex doubled, the copies used by the faces: welding undoes it
  split.V.conservativeResize(2 * box.V.rows(), 3);
  split.V.bottomRows(box.V.rows()) = box.V;
  split.F.array() += static_cast<int>(box.V.rows());
  const std::string xml = dso_model_xml(box);
  EXPECT_EQ(dso_model_xml(split), xml);
  const std::vector<double> v = attribute(xml, "vertex");
  ASSERT_EQ(v.size(), 24u);  // 8 corners
  double max_abs = 0, min_z = 1;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i % 3 != 2) max_abs = std::max(max_abs, std::abs(v[i]));
    if (i % 3 == 2) min_z = std::min(min_z, v[i]);
  }
  EXPECT_DOUBLE_EQ(min_z, 0.0);     // lowest vertex on the ground
  EXPECT_DOUBLE_EQ(max_abs, 0.25);  // x extent 0.4 of 0.8: the largest |coordinate| (z, centred) is 0.5
  EXPECT_EQ(attribute(xml, "face").size(), 36u);
  // Sorted by rounded coordinates: x, then y, then z ascending.
  for (size_t i = 3; i < v.size(); i += 3) {
    const std::array<double, 3> a{v[i - 3], v[i - 2], v[i - 1]}, b{v[i], v[i + 1], v[i + 2]};
    EXPECT_LT(a, b);
  }
}

TEST(MujocoDso, ABoxStandsAndAConeOnItsApexFalls) {
  if (!mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo";
  EXPECT_EQ(mujoco_version(), "4.1.0");
  const DsoResult box = dso_protocol_mujoco(test::placed(test::box(0.4, 0.4, 0.8)), DsoSettings{});
  EXPECT_LT(box.angle_deg, 1.0);
  EXPECT_FALSE(box.unstable);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const DsoResult cone =
      dso_protocol_mujoco(test::placed(test::rotated(test::cone(0.3, 0.8, 48), tilt)), DsoSettings{});
  EXPECT_GT(cone.tilt_deg, 45.0);
  EXPECT_TRUE(cone.unstable);
}

TEST(MujocoDso, EnginesParseAndUnknownOnesAreRefused) {
  EXPECT_EQ(parse_dso_engine("mujoco"), DsoEngine::kMujoco);
  EXPECT_EQ(parse_dso_engine("native"), DsoEngine::kNative);
  EXPECT_THROW(parse_dso_engine("warp"), std::invalid_argument);
}

}  // namespace
}  // namespace atlas
