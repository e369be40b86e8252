// Atlas3D's geometric losses (docs/protocol.md §5): closed forms, the independent reading of the authors'
// L_stable, central finite differences of every gradient on generic meshes, and the invariances
// the losses must have (translation, and rotation or scale where they hold).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "engine/mesh/mass_properties.h"
#include "methods/atlas3d/l_b_lap.h"
#include "methods/atlas3d/l_normal.h"
#include "methods/atlas3d/l_stable.h"
#include "tests/support/finite_difference.h"
#include "tests/support/generic_shapes.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

using test::gradient_error;

/// The authors' _stability_loss read literally (Y @ R_z @ R_y, row vectors), with how close the
/// evaluation is to a kink: the smallest |h0 - h_jk| and the smallest gap between the lowest and
/// the second-lowest height, over the upright pose and every tilt.
struct StableReference {
  double value = 0;
  double hinge_margin = std::numeric_limits<double>::infinity();
  double argmin_margin = std::numeric_limits<double>::infinity();
  int active = 0;
};

StableReference stable_reference(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  StableReference ref;
  const Eigen::Vector3d c = signed_volume_centroid(V, F);
  const Eigen::MatrixX3d Y = V.rowwise() - c.transpose();
  auto lowest_two = [&](const Eigen::VectorXd& z) {
    std::vector<double> s(z.data(), z.data() + z.size());
    std::partial_sort(s.begin(), s.begin() + 2, s.end());
    ref.argmin_margin = std::min(ref.argmin_margin, s[1] - s[0]);
    return s[0];
  };
  const double h0 = -lowest_two(Y.col(2));
  for (int j = 0; j < 20; ++j)
    for (int k = 1; k <= 10; ++k) {
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(2 * M_PI * j / 20, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d Ry = Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitY()).toRotationMatrix();
      const Eigen::MatrixX3d rotated = Y * Rz * Ry;
      const double h = -lowest_two(rotated.col(2));
      ref.hinge_margin = std::min(ref.hinge_margin, std::abs(h0 - h));
      if (h0 - h > 0) ++ref.active;
      ref.value += std::max(h0 - h, 0.0) / 200;
    }
  return ref;
}

/// A tall, lopsided, randomly perturbed closed mesh about a metre high: generic positions.
Mesh generic_closed_mesh() {
  Mesh m = test::sphere(0.5, 1);  // 42 vertices, 80 faces
  m.V.col(2) *= 1.6;
  return test::perturbed(m, 0.06, 13);
}

// ---------------------------------------------------------------------------------------------
// L_stable

TEST(LStable, UprightBoxIsZeroWithZeroGradient) {
  const Mesh m = test::box(0.2, 0.2, 0.3, Eigen::Vector3d(0, 0, 0.15), 2);
  const LossValue L = L_stable(m.V, m.F);
  EXPECT_EQ(L.value, 0.0);
  ASSERT_EQ(L.gradient.rows(), m.V.rows());
  EXPECT_EQ(L.gradient.cwiseAbs().maxCoeff(), 0.0);
}

TEST(LStable, EggOnItsTipIsPositive) {
  const Mesh m = test::egg(0.06, 0.09, 3);
  ASSERT_EQ(m.V(0, 2), 0.0);
  ASSERT_EQ((m.V.col(2).array() > 1e-6).count(), m.V.rows() - 1);  // the tip alone is lowest
  const LossValue L = L_stable(m.V, m.F);
  // Balanced on a point, the smallest tilts lower the centre of mass by about c_z (1 - cos theta).
  const Eigen::Vector3d c = signed_volume_centroid(m.V, m.F);
  EXPECT_GT(L.value, c.z() * (1 - std::cos(0.01)));
  EXPECT_GT(L.gradient.norm(), 0.0);
}

TEST(LStable, TiedLowestVerticesShareTheGradientEqually) {
  // An upright box held 1 cm up on two feet, points at x = -5 cm and +5 cm not referenced by F,
  // so only the minima reach them (no centre-of-mass path). The feet tie for the lowest point
  // upright, and (to rounding) for tilts about the x axis; mirror symmetry x -> -x maps the body
  // and the 20 azimuths onto themselves, so equal sharing gives mirrored gradients.
  const Mesh box = test::box(0.2, 0.2, 0.3, Eigen::Vector3d(0, 0, 0.16));
  Eigen::MatrixX3d V(box.V.rows() + 2, 3);
  V << box.V, Eigen::RowVector3d(-0.05, 0, 0), Eigen::RowVector3d(0.05, 0, 0);
  const Eigen::Index left = box.V.rows(), right = left + 1;
  const LossValue L = L_stable(V, box.F);
  ASSERT_GT(L.value, 0);
  EXPECT_LT(L.gradient(left, 2), 0.0);
  EXPECT_NEAR(L.gradient(left, 2), L.gradient(right, 2), 1e-15);
  EXPECT_NEAR(L.gradient(left, 0), -L.gradient(right, 0), 1e-15);
  EXPECT_NEAR(L.gradient(left, 1), L.gradient(right, 1), 1e-15);
  const double scale = L.gradient.cwiseAbs().colwise().sum().maxCoeff();
  EXPECT_LT(L.gradient.colwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale);
  // The common-mode move of both feet is a true derivative: central differences agree.
  const double h = 1e-7;
  Eigen::MatrixX3d up = V, down = V;
  up(left, 2) += h, up(right, 2) += h, down(left, 2) -= h, down(right, 2) -= h;
  const double fd = (L_stable(up, box.F).value - L_stable(down, box.F).value) / (2 * h);
  EXPECT_NEAR(L.gradient(left, 2) + L.gradient(right, 2), fd, 1e-6 * std::abs(fd));
}

TEST(LStable, MatchesTheAuthorsRowVectorRotations) {
  const Mesh m = generic_closed_mesh();
  const StableReference ref = stable_reference(m.V, m.F);
  EXPECT_NEAR(L_stable(m.V, m.F).value, ref.value, 1e-14);
  const Mesh e = test::egg(0.06, 0.09, 3);
  EXPECT_NEAR(L_stable(e.V, e.F).value, stable_reference(e.V, e.F).value, 1e-14);
}

TEST(LStable, VerticesAtTheBottomFiltersThresholdCountAsTheyShould) {
  // Only vertices near the bottom are searched for a tilt's lowest point. Points placed on the
  // filter's threshold (z = tan(max_tilt) r from the lowest vertex, to within 1e-15 .. 1e-5 of it,
  // on the side a 0.1 rad tilt lowers) tie with the tip under that tilt or just miss: the value
  // must be the authors' search over every vertex, to rounding.
  const Mesh egg = test::egg(0.06, 0.09, 3);
  const double r = 0.03, t = 0.1;
  const std::vector<double> offsets = {-1e-5, -1e-12, -1e-15, 0.0, 1e-15, 1e-12, 1e-5};
  Eigen::MatrixX3d V(egg.V.rows() + Eigen::Index(offsets.size()), 3);
  V.topRows(egg.V.rows()) = egg.V;
  for (size_t k = 0; k < offsets.size(); ++k)
    V.row(egg.V.rows() + Eigen::Index(k)) =
        Eigen::RowVector3d(-r, 1e-4 * double(k), r * std::tan(t) * (1 + offsets[k]));
  const double value = L_stable(V, egg.F).value, reference = stable_reference(V, egg.F).value;
  EXPECT_NEAR(value, reference, 1e-14);
  // The points matter: without them the value differs by a thousand times that.
  EXPECT_GT(std::abs(L_stable(egg.V, egg.F).value - value), 1e-11);
}

TEST(LStable, GradientMatchesCentralDifferences) {
  const Mesh m = generic_closed_mesh();
  const double h = 1e-7;
  // The check is only meaningful away from the kinks: unique minima and no hinge term near 0
  // within the stencil (a coordinate step of h moves any height by at most ~2h).
  const StableReference ref = stable_reference(m.V, m.F);
  ASSERT_GT(ref.hinge_margin, 200 * h);
  ASSERT_GT(ref.argmin_margin, 200 * h);
  ASSERT_GT(ref.active, 20);  // both hinge branches are exercised
  ASSERT_LT(ref.active, 180);
  const LossValue L = L_stable(m.V, m.F);
  // Every vertex is reached through the centre of mass.
  EXPECT_EQ((L.gradient.rowwise().norm().array() > 0).count(), m.V.rows());
  const double error = gradient_error(
      "L_stable", [&](const Eigen::MatrixX3d& W) { return L_stable(W, m.F).value; }, L.gradient, m.V, h);
  EXPECT_LT(error, 1e-4);
}

TEST(LStable, TranslationInvariantAndHomogeneousOfDegreeOne) {
  const Mesh m = generic_closed_mesh();
  const LossValue L = L_stable(m.V, m.F);
  ASSERT_GT(L.value, 0);
  const Eigen::MatrixX3d moved = m.V.rowwise() + Eigen::RowVector3d(3.0, -2.0, 0.5);
  EXPECT_NEAR(L_stable(moved, m.F).value, L.value, 1e-12);
  // Invariant to translation: the gradient sums to zero (centre of mass and lowest points move
  // together). Scaling about the origin scales the loss: sum_i x_i . g_i = L (Euler).
  const double scale = L.gradient.cwiseAbs().colwise().sum().maxCoeff();
  EXPECT_LT(L.gradient.colwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_NEAR((m.V.array() * L.gradient.array()).sum(), L.value, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// L_normal

TEST(LNormal, FaceAdjacencyOfAClosedMesh) {
  const Mesh m = test::sphere(1.0, 2);
  const FaceAdjacency A = face_adjacency(m.F);
  EXPECT_EQ(A.pairs.size() * 2, size_t(3 * m.F.rows()));
  EXPECT_EQ(A.min_vertices, m.V.rows());
  for (const FacePair& p : A.pairs) {
    EXPECT_LT(p.faces[0], p.faces[1]);
    EXPECT_TRUE(p.opposed);
  }
}

TEST(LNormal, UnitCubeIsTwoThirds) {
  // 12 cube edges between perpendicular faces (term 1), 6 diagonals inside a side (term 0).
  const Mesh m = test::box(1, 1, 1);
  const FaceAdjacency A = face_adjacency(m.F);
  ASSERT_EQ(A.pairs.size(), 18u);
  const LossValue L = L_normal(m.V, A);
  EXPECT_NEAR(L.value, 2.0 / 3.0, 1e-15);
  EXPECT_EQ(L_normal(m.V, m.F).value, L.value);
  // A fine sphere is nearly smooth.
  const Mesh s = test::sphere(1.0, 4);
  EXPECT_LT(L_normal(s.V, s.F).value, 1e-3);
}

TEST(LNormal, GradientMatchesCentralDifferences) {
  Mesh m = test::perturbed(test::sphere(0.5, 1), 0.06, 7);
  for (bool flip_one : {false, true}) {
    if (flip_one) std::swap(m.F(0, 1), m.F(0, 2));  // its three pairs take the (p, q, s) branch
    const FaceAdjacency A = face_adjacency(m.F);
    const int opposed = int(std::count_if(A.pairs.begin(), A.pairs.end(), [](const FacePair& p) { return p.opposed; }));
    EXPECT_EQ(opposed, int(A.pairs.size()) - (flip_one ? 3 : 0));
    const LossValue L = L_normal(m.V, A);
    const double error = gradient_error(
        flip_one ? "L_normal (one face flipped)" : "L_normal",
        [&](const Eigen::MatrixX3d& W) { return L_normal(W, A).value; }, L.gradient, m.V, 1e-6);
    EXPECT_LT(error, 1e-4);
  }
}

/// The definition term by term: each pair's 1 - n_f . n_g in forward-mode Jets over its four
/// vertices (what L_normal computed before it shared each face's normal between its pairs).
LossValue l_normal_per_pair_jets(const Eigen::MatrixX3d& V, const FaceAdjacency& A) {
  using Jet = ceres::Jet<double, 12>;
  using V3 = Eigen::Matrix<Jet, 3, 1>;
  LossValue out;
  out.gradient = Eigen::MatrixX3d::Zero(V.rows(), 3);
  const double w = 1.0 / double(A.pairs.size());
  for (const FacePair& pair : A.pairs) {
    V3 x[4];
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) x[a][k] = Jet(V(pair.vertices[a], k), 3 * a + k);
    const V3 nf = (x[1] - x[0]).cross(x[2] - x[0]);
    const V3 ng = pair.opposed ? V3((x[0] - x[1]).cross(x[3] - x[1])) : V3((x[1] - x[0]).cross(x[3] - x[0]));
    const Jet ff = nf.squaredNorm(), gg = ng.squaredNorm();
    const Jet term = (ff == Jet(0.0) || gg == Jet(0.0)) ? Jet(1.0) : Jet(1.0) - nf.dot(ng) / sqrt(ff * gg);
    out.value += w * term.a;
    for (int a = 0; a < 4; ++a) out.gradient.row(pair.vertices[a]) += w * term.v.segment<3>(3 * a).transpose();
  }
  return out;
}

TEST(LNormal, MatchesThePerPairJetDefinition) {
  Mesh m = test::perturbed(test::sphere(0.5, 2), 0.05, 11);
  std::swap(m.F(3, 1), m.F(3, 2));          // a face wound the other way: its pairs take the (p, q, s) branch
  m.V.row(m.F(7, 2)) = m.V.row(m.F(7, 0));  // a zero-area face (two corners at one point)
  const FaceAdjacency A = face_adjacency(m.F);
  const LossValue fast = L_normal(m.V, A), ref = l_normal_per_pair_jets(m.V, A);
  EXPECT_NEAR(fast.value, ref.value, 1e-14);
  const double scale = ref.gradient.cwiseAbs().maxCoeff();
  EXPECT_LT((fast.gradient - ref.gradient).cwiseAbs().maxCoeff(), 1e-11 * scale);
}

TEST(LNormal, InvariantToTranslationRotationAndScale) {
  const Mesh m = test::perturbed(test::sphere(0.5, 1), 0.06, 7);
  const LossValue L = L_normal(m.V, m.F);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d moved = ((2.5 * m.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, -4, 2)).eval();
  EXPECT_NEAR(L_normal(moved, m.F).value, L.value, 1e-14);
  const double scale = L.gradient.cwiseAbs().colwise().sum().maxCoeff();
  Eigen::Vector3d force = L.gradient.colwise().sum().transpose(), torque = Eigen::Vector3d::Zero();
  double virial = 0;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d x = m.V.row(i).transpose(), g = L.gradient.row(i).transpose();
    torque += x.cross(g);
    virial += x.dot(g);
  }
  EXPECT_LT(force.cwiseAbs().maxCoeff(), 1e-12 * scale);   // translation
  EXPECT_LT(torque.cwiseAbs().maxCoeff(), 1e-12 * scale);  // rotation about the origin
  EXPECT_LT(std::abs(virial), 1e-12 * scale);              // scale about the origin
}

// ---------------------------------------------------------------------------------------------
// L_b-lap

TEST(LBLap, ConeTipClosedForm) {
  // Only the apex is in the bottom band; its neighbours are the base ring, mean (0, 0, h).
  const double h = 0.2;
  const Mesh m = test::cone(0.1, h, 12);
  for (BLapForm form : {BLapForm::abs_z, BLapForm::norm}) {
    const LossValue L = L_b_lap(m.V, m.F, {form});
    EXPECT_NEAR(L.value, h, 1e-15);
    EXPECT_NEAR(L.gradient(0, 2), -1.0, 1e-14);
    EXPECT_NEAR(L.gradient(1, 2), 0.0, 1e-15);  // the base centre is not the apex's neighbour
    for (Eigen::Index i = 2; i < m.V.rows(); ++i) EXPECT_NEAR(L.gradient(i, 2), 1.0 / 12, 1e-14);
    EXPECT_LT(L.gradient.leftCols(2).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(LBLap, DefaultIsTheAuthorsZForm) {
  EXPECT_EQ(BLapSettings{}.form, BLapForm::abs_z);
  EXPECT_EQ(BLapSettings{}.bottom_fraction, 0.02);
  // A flat mesh has no bottom band (z < z_min is empty): 0, not the authors' 0/0.
  Mesh flat = test::box(1, 1, 1);
  flat.V.col(2).setZero();
  EXPECT_EQ(L_b_lap(flat.V, flat.F).value, 0.0);
}

TEST(LBLap, GradientMatchesCentralDifferencesForBothForms) {
  // A box with a 4 x 4 grid of bottom vertices, jittered by 2 mm: the band (z_min + 12 mm) holds
  // exactly the bottom face, far from every other vertex.
  const Mesh m = test::perturbed(test::box(0.4, 0.4, 0.6, Eigen::Vector3d(0, 0, 0.3), 3), 2e-3, 99);
  const double z_min = m.V.col(2).minCoeff(), z_max = m.V.col(2).maxCoeff();
  const double threshold = z_min + 0.02 * (z_max - z_min);
  int in_band = 0;
  double band_margin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    in_band += m.V(i, 2) < threshold;
    band_margin = std::min(band_margin, std::abs(m.V(i, 2) - threshold));
  }
  ASSERT_EQ(in_band, 16);
  ASSERT_GT(band_margin, 1e-3);
  const double h = 1e-7;
  for (BLapForm form : {BLapForm::abs_z, BLapForm::norm}) {
    const BLapSettings settings{form};
    const LossValue L = L_b_lap(m.V, m.F, settings);
    ASSERT_GT(L.value, 0);
    const double error = gradient_error(
        form == BLapForm::abs_z ? "L_b-lap |delta_z|" : "L_b-lap ||delta||",
        [&](const Eigen::MatrixX3d& W) { return L_b_lap(W, m.F, settings).value; }, L.gradient, m.V, h);
    EXPECT_LT(error, 1e-4);
  }
}

TEST(LBLap, TranslationInvariantAndHomogeneousOfDegreeOne) {
  const Mesh m = test::perturbed(test::box(0.4, 0.4, 0.6, Eigen::Vector3d(0, 0, 0.3), 3), 2e-3, 99);
  for (BLapForm form : {BLapForm::abs_z, BLapForm::norm}) {
    const LossValue L = L_b_lap(m.V, m.F, {form});
    const Eigen::MatrixX3d moved = m.V.rowwise() + Eigen::RowVector3d(-1.0, 2.0, 3.0);
    EXPECT_NEAR(L_b_lap(moved, m.F, {form}).value, L.value, 1e-12);
    const double scale = L.gradient.cwiseAbs().colwise().sum().maxCoeff();
    EXPECT_LT(L.gradient.colwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_NEAR((m.V.array() * L.gradient.array()).sum(), L.value, 1e-12);
  }
}

}  // namespace
}  // namespace atlas
