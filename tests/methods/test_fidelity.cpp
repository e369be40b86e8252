// The fidelity term that stands in for SDS (L_laplacian, L_chamfer): zero at the input, central
// finite differences of both gradients on a generic mesh, translation behaviour, and the
// nearest-point grid behind L_chamfer against brute force.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "mesh/shapes.h"
#include "methods/atlas3d/l_fidelity.h"
#include "methods/finite_difference.h"
#include "methods/atlas3d/point_grid.h"
#include "methods/test_shapes.h"

namespace atlas {
namespace {

using test::gradient_error;

/// The input (a generic sphere) and a moved copy of it: every vertex displaced independently.
struct Pair {
  Mesh input = test::perturbed(test::sphere(0.5, 2), 0.02, 5);
  Eigen::MatrixX3d moved = test::perturbed(input, 0.03, 11).V;
};

TEST(Fidelity, ZeroAtTheInput) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  EXPECT_NEAR(L_laplacian(p.input.V, ref).value, 0, 1e-20);
  EXPECT_EQ(L_chamfer(p.input.V, ref).value, 0);
  EXPECT_EQ(L_chamfer(p.input.V, ref).gradient.cwiseAbs().maxCoeff(), 0);
}

TEST(Fidelity, LaplacianGradientMatchesCentralDifferences) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const LossValue l = L_laplacian(p.moved, ref);
  ASSERT_GT(l.value, 0);
  const double err = gradient_error(
      "L_laplacian", [&](const Eigen::MatrixX3d& V) { return L_laplacian(V, ref).value; }, l.gradient, p.moved, 1e-6);
  EXPECT_LT(err, 1e-6);
}

TEST(Fidelity, ChamferGradientMatchesCentralDifferences) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const LossValue l = L_chamfer(p.moved, ref);
  ASSERT_GT(l.value, 0);
  // h far below the gap between nearest and second-nearest distances: assignments do not switch.
  const double err = gradient_error(
      "L_chamfer", [&](const Eigen::MatrixX3d& V) { return L_chamfer(V, ref).value; }, l.gradient, p.moved, 1e-7);
  EXPECT_LT(err, 1e-5);
}

TEST(Fidelity, LaplacianIgnoresTranslationChamferDoesNot) {
  const Pair p;
  const FidelityReference ref = fidelity_reference(p.input.V, p.input.F);
  const Eigen::MatrixX3d shifted = p.input.V.rowwise() + Eigen::RowVector3d(0.1, -0.05, 0.2);
  EXPECT_NEAR(L_laplacian(shifted, ref).value, 0, 1e-20);
  EXPECT_GT(L_chamfer(shifted, ref).value, 0);
  // A pure translation t of every vertex: each nearest vertex is itself at most, so L <= |t|^2 / diag^2.
  EXPECT_LE(L_chamfer(shifted, ref).value, 0.0525 / (ref.diagonal * ref.diagonal) + 1e-15);
}

TEST(PointGrid, NearestMatchesBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Mesh s = test::perturbed(test::sphere(1.0, 3), 0.05, 2);
  const PointGrid grid(s.V);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q(2 * u(rng), 2 * u(rng), 2 * u(rng));  // inside and outside the grid's box
    Eigen::Index best = 0;
    (s.V.rowwise() - q.transpose()).rowwise().squaredNorm().minCoeff(&best);
    ASSERT_EQ(grid.nearest(q), best) << "query " << q.transpose();
    for (const Eigen::Index hint : {Eigen::Index(0), best, Eigen::Index(k % s.V.rows())})
      ASSERT_EQ(grid.nearest(q, hint), best) << "query " << q.transpose() << ", hint " << hint;
  }
}

TEST(PointGrid, AHintKeepsTheLowerIndexOnTies) {
  // Duplicated points (a UV seam): the lower index wins whichever copy the search starts from.
  Eigen::MatrixX3d P(4, 3);
  P << 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0;
  const PointGrid grid(P);
  const Eigen::Vector3d q(0.9, 0.05, 0);
  EXPECT_EQ(grid.nearest(q), 1);
  EXPECT_EQ(grid.nearest(q, 2), 1);
  EXPECT_EQ(grid.nearest(q, 3), 1);
}

}  // namespace
}  // namespace atlas
