// L_stand's reverse-mode gradient against central finite differences: a tall box balanced just
// past its edge (it tips slowly on two fixed corners, so no contact switches inside the stencil)
// at T = 0.05, 0.5 and 2 s in both mass conventions, and a corpus mesh along random directions.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/load_upright.h"
#include "engine/mesh/place_upright.h"
#include "engine/sim/build_sim_model.h"
#include "methods/atlas3d/l_stand.h"
#include "tests/support/finite_difference.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

// A 0.2 x 0.2 x 1 m box tilted about x by `past` beyond its balance angle atan(0.2 / 1), standing
// on its lower edge: gravity tips it over slowly.
Mesh tipping_box(double past) {
  const double balance = std::atan(0.2 / 1.0);
  Mesh m = test::rotated(test::box(0.2, 0.2, 1.0),
                         Eigen::AngleAxisd(balance + past, Eigen::Vector3d::UnitX()).toRotationMatrix());
  place_upright(m, exact_mass_properties(m.V, m.F, 1000).com);
  return m;
}

double loss_at(const Mesh& mesh, const Eigen::MatrixX3d& V, const StandSettings& st) {
  Mesh m = mesh;
  m.V = V;
  return L_stand(m, st).value;
}

// Largest entry error of the gradient against central differences, over the largest FD entry.
double relative_fd_error(const Mesh& mesh, const StandSettings& st, double h) {
  const LossValue lv = L_stand(mesh, st);
  const Eigen::MatrixX3d fd =
      test::central_difference([&](const Eigen::MatrixX3d& V) { return loss_at(mesh, V, st); }, mesh.V, h);
  EXPECT_GT(fd.cwiseAbs().maxCoeff(), 0.0);
  const double error = test::relative_error(lv.gradient, fd);
  std::printf("L_stand FD: T = %g s, profile %s: L = %.6g, relative error %.2e\n", st.T, st.profile.name.c_str(),
              lv.value, error);
  return error;
}

class StandGradient : public ::testing::TestWithParam<std::tuple<double, const char*>> {};

TEST_P(StandGradient, MatchesCentralDifferences) {
  const auto [T, profile] = GetParam();
  StandSettings st;
  st.T = T;
  st.profile = physics_profile(profile);
  const Mesh box = tipping_box(0.0005);
  if (st.profile.mass == MassConvention::kAtlas3d)  // constants in the gradient: hold them in the differences too
    st.held_mass_inertia = mass_properties(box, st.profile.mass, st.profile.density);
  const double value = L_stand(box, st).value;
  EXPECT_GT(value, 0.0);
  EXPECT_LT(relative_fd_error(box, st, 1e-6), 1e-4) << "T = " << T << " s, profile " << profile << ", L = " << value;
}

INSTANTIATE_TEST_SUITE_P(TippingBox, StandGradient,
                         ::testing::Combine(::testing::Values(0.05, 0.5, 2.0), ::testing::Values("atlas3d", "exact")));

// On a sphere the normal turns with the contact point, so the law's Jacobian has its normal
// columns too (on planes they are zero and not seeded).
TEST(StandGradient, MatchesCentralDifferencesOnASphere) {
  StandSettings st;
  st.platform = sphere_platform(20.0);
  const Mesh box = tipping_box(0.0005);
  st.held_mass_inertia = mass_properties(box, st.profile.mass, st.profile.density);
  for (const double T : {0.05, 0.5}) {
    st.T = T;
    EXPECT_GT(L_stand(box, st).value, 0.0);
    EXPECT_LT(relative_fd_error(box, st, 1e-6), 1e-4) << "T = " << T << " s on a sphere of radius 20 m";
  }
}

TEST(StandGradient, ZeroForABoxThatStands) {
  // Resting flat, nothing turns: L = 0 and the gradient vanishes.
  Mesh box = test::box(0.4, 0.4, 0.4);
  place_upright(box, exact_mass_properties(box.V, box.F, 1000).com);
  StandSettings st;
  st.T = 0.5;
  const LossValue lv = L_stand(box, st);
  EXPECT_LT(lv.value, 1e-20);
  EXPECT_LT(lv.gradient.cwiseAbs().maxCoeff(), 1e-8);
}

TEST(StandGradient, AReusedLayoutChangesNoBit) {
  // The refinement keeps the candidates' clustering from one iterate to the next: the value and
  // gradient on a moved iterate are the same, bit for bit, as with a clustering built anew, and
  // the value alone (L_stand_value) is the same as the value with the gradient.
  // A tipping cylinder of 2 x 64 wall vertices and a cap fan.
  Mesh m = test::cylinder(0.1, 1.0, 64, 0.21, 12);
  place_upright(m, exact_mass_properties(m.V, m.F, 1000).com);
  StandSettings st;
  st.T = 0.3;
  CandidateLayout layout;
  const LossValue first = L_stand(m, st, &layout);
  ASSERT_EQ(layout.clusters.order.size(), size_t(m.V.rows()));
  EXPECT_GT(first.value, 0.0);
  Mesh moved = m;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3);
  for (Eigen::Index i = 0; i < moved.V.rows(); ++i)
    for (int k = 0; k < 2; ++k) moved.V(i, k) += u(rng);
  const LossValue reused = L_stand(moved, st, &layout), fresh = L_stand(moved, st);
  EXPECT_EQ(reused.value, fresh.value);
  EXPECT_EQ(reused.gradient, fresh.gradient);
  EXPECT_EQ(L_stand_value(moved, st, &layout), fresh.value);
  EXPECT_EQ(L_stand_value(moved, st), fresh.value);
  EXPECT_NE(reused.value, first.value);
}

TEST(StandGradient, CorpusMeshAlongRandomDirections) {
  // elk (1645 vertices) tips onto a fourth foot; along seeded random directions of all vertices
  // the directional derivative matches central differences.
  const std::string path = std::string(ATLAS_TEST_CORPUS) + "/data/meshes/elk.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "corpus not extracted (scripts/setup.sh): " << path;
  StandSettings st;
  st.T = 0.05;
  const Mesh elk = load_upright(path, "+y", st.profile.mass, 1.0);
  st.held_mass_inertia = mass_properties(elk, st.profile.mass, st.profile.density);
  const LossValue lv = L_stand(elk, st);
  ASSERT_GT(lv.value, 0.0);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::MatrixX3d D(elk.V.rows(), 3);
    for (Eigen::Index i = 0; i < D.size(); ++i) D.data()[i] = static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5;
    const double h = 1e-6;
    const double fd = (loss_at(elk, elk.V + h * D, st) - loss_at(elk, elk.V - h * D, st)) / (2 * h);
    const double analytic = (lv.gradient.array() * D.array()).sum();
    std::printf("L_stand FD, elk, direction %d: analytic %.10g, central %.10g, relative %.2e\n", trial, analytic, fd,
                std::abs(analytic - fd) / std::abs(fd));
    EXPECT_NEAR(analytic, fd, 1e-4 * std::abs(fd)) << "direction " << trial;
  }
}

}  // namespace
}  // namespace atlas
